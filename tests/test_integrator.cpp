// Integrator settings and failure reporting.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/simulation.hpp"
#include "systems.hpp"

namespace molten {
namespace {

TEST(Integrator, NonFiniteStateStopsNamingStepParticleAndQuantity) {
  // A non-finite velocity on particle 40: through the bond dashpots it makes
  // the forces of its neighbours non-finite too. The check names the first
  // particle (in storage order) with any non-finite value.
  testing::System s = testing::fcc_system(5, true, 1.0, 0.05, 3, 0.1);
  s.store.vx[40] = std::numeric_limits<double>::quiet_NaN();
  PairModel damped;
  damped.pair_damping = 0.5;
  try {
    Simulation sim(s.store, s.box, damped, IntegratorSettings{});
    sim.run(10);
    FAIL() << "the run should have stopped";
  } catch (const NonFiniteError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.step, 0) << "detected in the initial evaluation, before any step";
    if (e.where.id == 40) {
      EXPECT_EQ(e.where.quantity, "velocity x") << what;
    } else {
      EXPECT_EQ(e.where.quantity.rfind("force", 0), 0u) << what;
    }
    EXPECT_NE(what.find("particle id " + std::to_string(e.where.id)), std::string::npos) << what;
    EXPECT_NE(what.find("at step 0"), std::string::npos) << what;
    EXPECT_FALSE(std::isfinite(e.where.value));
  }
}

TEST(Integrator, InvalidSettingsAreRefused) {
  const testing::System s = testing::fcc_system(4, true);
  IntegratorSettings bad;
  bad.dt = 0.0;
  EXPECT_THROW(Simulation(s.store, s.box, PairModel{}, bad), std::invalid_argument);
  bad = IntegratorSettings{};
  bad.heat_substeps = 0;
  EXPECT_THROW(Simulation(s.store, s.box, PairModel{}, bad), std::invalid_argument);
  bad = IntegratorSettings{};
  bad.mechanics = false;
  bad.heat = false;
  EXPECT_THROW(Simulation(s.store, s.box, PairModel{}, bad), std::invalid_argument);
}

TEST(Integrator, MechanicalStabilityEstimateOfPerfectLattice) {
  // FCC at r_o, m = 2, n = 4: each bond's stiffness is |U''| + |U'| / r of the
  // weighted U = w phi. The 12 first-shell bonds sit at r_a, where phi' = 0,
  // phi'' = 8 e_o / r_o^2 and the weight adds its curvature -6 / (r_b - r_a)^2
  // times phi = -e_o; 6 second-shell bonds at sqrt(2) r_o. Gershgorin gives
  // omega^2 <= 2 sum kappa / m.
  LatticeSpec spec;
  spec.cells = {4, 4, 4};
  ParticleStore store;
  add_lattice(store, spec);
  const Simulation sim(store, lattice_box(spec), PairModel{}, IntegratorSettings{});
  const StabilityEstimate est = sim.stability();
  const double width = std::sqrt(3.0) - 1.0;
  const double first_shell = 8.0 + 6.0 / (width * width);
  const double r = std::sqrt(2.0), s2 = 0.5, s4 = 0.25, t = (r - 1.0) / width;
  const double w = 1.0 + t * t * (2.0 * t - 3.0), dw = 6.0 * t * (t - 1.0) / width;
  const double ddw = (12.0 * t - 6.0) / (width * width);
  const double phi = s4 - 2.0 * s2, dphi = 4.0 * (s2 - s4) / r, ddphi = 4.0 * (5.0 * s4 - 3.0 * s2) / (r * r);
  const double second_shell = std::abs(ddw * phi + 2.0 * dw * dphi + w * ddphi) + std::abs(dw * phi + w * dphi) / r;
  const double omega2 = 2.0 * (12.0 * first_shell + 6.0 * second_shell);
  EXPECT_NEAR(est.dt_mechanics, 2.0 / std::sqrt(omega2), 1e-12);
  EXPECT_NEAR(est.dt_mechanics, 0.0872, 1e-4);
}

}  // namespace
}  // namespace molten
