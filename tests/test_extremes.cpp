// Numerical sanity at the edges of geometry (issue 6, "Stability at the
// extremes"): coincident and nearly coincident particles, a single particle,
// an empty system, a particle far outside the others' box.

#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.hpp"
#include "systems.hpp"

namespace molten {
namespace {

ParticleStore two_at(double distance) {
  ParticleStore s;
  s.add({Vec3(5.0, 5.0, 5.0)});
  s.add({Vec3(5.0 + distance, 5.0, 5.0)});
  return s;
}

const Box kRoom = Box::open(Vec3::Zero(), Vec3::Constant(10.0));

TEST(Extremes, CoincidentOrNearlyCoincidentParticlesAreRefusedByName) {
  for (double d : {0.0, 1e-6, 0.05}) {
    try {
      Simulation sim(two_at(d), kRoom, PairModel{});
      FAIL() << "a pair " << d << " apart should be refused";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("particles id 0 and id 1"), std::string::npos) << what;
      EXPECT_NE(what.find("closer than 0.1"), std::string::npos) << what;
    }
  }
  // Just outside the limit the pair is legal, strongly repulsive and finite.
  Simulation sim(two_at(0.11), kRoom, PairModel{});
  EXPECT_TRUE(std::isfinite(sim.store().fx[0]));
  EXPECT_LT(sim.store().fx[0], -1e3);
}

TEST(Extremes, SingleParticleDriftsFreely) {
  ParticleStore s;
  s.add({Vec3(5.0, 5.0, 5.0), Vec3(0.1, 0.0, 0.0), 1.0, 2.0});
  Simulation sim(s, kRoom, PairModel{});
  sim.run(100);
  EXPECT_NEAR(sim.store().x[0], 5.0 + 0.1 * 100 * 0.005, 1e-12);
  EXPECT_EQ(sim.store().n_neighbours[0], 0.0);
  EXPECT_EQ(sim.store().heat_rate[0], 0.0);
  EXPECT_EQ(sim.store().psi[0], 2.0) << "nothing to exchange heat with";
}

TEST(Extremes, EmptySystemRuns) {
  Simulation sim(ParticleStore{}, kRoom, PairModel{});
  sim.run(10);
  EXPECT_EQ(sim.step_count(), 10);
  const Energies e = sim.energies();
  EXPECT_EQ(e.kinetic + e.potential + e.thermal, 0.0);
}

TEST(Extremes, ParticleFarOutsideTheBoxKeepsTheRestExact) {
  // An open box: a particle 1e12 r_o away is binned without a huge grid and
  // does not disturb the block's forces.
  testing::System block = testing::fcc_system(4, false, 1.0, 0.02);
  Simulation reference(block.store, block.box, PairModel{});
  ParticleStore with_stray = block.store;
  with_stray.add({Vec3(1e12, -1e12, 3.0)});
  Simulation sim(with_stray, block.box, PairModel{});
  sim.run(20);
  reference.run(20);
  double largest = 0.0;
  for (std::size_t i = 0; i < sim.store().size(); ++i) {
    if (sim.store().id[i] == with_stray.id[with_stray.size() - 1]) continue;
    const auto k = reference.store().find(sim.store().id[i]);
    ASSERT_TRUE(k.has_value());
    largest = std::max(largest, (sim.store().position(i) - reference.store().position(*k)).norm());
  }
  // The stray changes the cell grid, hence the particles' order and the
  // summation order: round-off, not physics.
  EXPECT_LT(largest, 1e-12);
  const auto stray = sim.store().find(with_stray.id[with_stray.size() - 1]);
  ASSERT_TRUE(stray.has_value());
  EXPECT_EQ(sim.store().n_neighbours[*stray], 0.0);
  EXPECT_DOUBLE_EQ(sim.store().x[*stray], 1e12);
}

}  // namespace
}  // namespace molten
