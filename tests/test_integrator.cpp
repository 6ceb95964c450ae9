// Integrator settings and failure reporting.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>

#include "core/integrator.hpp"
#include "core/random.hpp"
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

// A store with forces and a heat rate set, as after an evaluation.
testing::System kicked_system(int cells) {
  testing::System s = testing::fcc_system(cells, true);
  Random rng(5);
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    s.store.fx[i] = rng.uniform(-1.0, 1.0);
    s.store.fy[i] = rng.uniform(-1.0, 1.0);
    s.store.fz[i] = rng.uniform(-1.0, 1.0);
    s.store.heat_rate[i] = rng.uniform(-0.1, 0.1);
  }
  return s;
}

bool same_bits(const AlignedBuffer<double>& a, const AlignedBuffer<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Integrator, KickAndProbeIsTheKickAndSeesEveryCheckedColumn) {
  // The closing kick of a step probes the columns check_finite checks. It must
  // change the store exactly as a kick without drift does and report a
  // non-finite value of any column, at indices spread over the store (the
  // first and last included), on the calling thread (6 cells: 864 particles)
  // and on the OpenMP team (16 cells: 16,384, above kStreamingParallelMin).
  BodyForces body;
  body.gravity = {0.0, 0.0, -0.5};
  body.drag = 0.1;
  const char* names[] = {"position x", "position y", "position z", "velocity x", "velocity y", "velocity z",
                         "force x",    "force y",    "force z",    "psi",        "heat rate"};
  for (const int cells : {6, 16}) {
    const testing::System s = kicked_system(cells);
    const std::size_t n = s.store.size();
    ParticleStore plain = s.store, probed = s.store;
    kick_drift(plain, 0.01, 0.0, body);
    EXPECT_FALSE(kick_and_probe(probed, 0.01, body)) << n << " particles, all finite";
    EXPECT_TRUE(same_bits(plain.vx, probed.vx) && same_bits(plain.vy, probed.vy) && same_bits(plain.vz, probed.vz))
        << n;
    EXPECT_TRUE(same_bits(plain.x, s.store.x) && same_bits(probed.x, s.store.x)) << "no drift, " << n;

    for (std::size_t q = 0; q < std::size(names); ++q) {
      for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
        ParticleStore t = s.store;
        AlignedBuffer<double>* columns[] = {&t.x, &t.y, &t.z, &t.vx, &t.vy, &t.vz, &t.fx, &t.fy, &t.fz,
                                            &t.psi, &t.heat_rate};
        const std::size_t at = q * (n - 1) / (std::size(names) - 1);
        (*columns[q])[at] = bad;
        ASSERT_TRUE(kick_and_probe(t, 0.01, body)) << names[q] << " = " << bad << " at " << at << " of " << n;
        const std::optional<NonFinite> found = first_non_finite(t);
        ASSERT_TRUE(found.has_value()) << names[q];
        EXPECT_EQ(found->index, at) << names[q];
        // A non-finite force makes the kicked velocity non-finite too, and the
        // velocity is reported first.
        const std::size_t reported = q >= 6 && q < 9 ? q - 3 : q;
        EXPECT_EQ(found->quantity, names[reported]) << names[q] << " = " << bad;
      }
    }

    // Finite before the kick, infinite after it: the probe reads the new velocity.
    ParticleStore overflow = s.store;
    overflow.fy[3] = 1e308;
    overflow.mass[3] = 1e-10;
    ASSERT_FALSE(first_non_finite(overflow).has_value());
    EXPECT_TRUE(kick_and_probe(overflow, 0.01, body)) << n;
    const std::optional<NonFinite> found = first_non_finite(overflow);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(found->index, 3u);
    EXPECT_EQ(found->quantity, "velocity y");

    // Finite values whose sum overflows (x + y first): the probe fires, and the search then finds nothing.
    ParticleStore large = s.store;
    large.x[5] = large.y[5] = 1.5e308;
    EXPECT_TRUE(kick_and_probe(large, 0.01, body)) << "0 * (1.5e308 + 1.5e308) is NaN";
    EXPECT_FALSE(first_non_finite(large).has_value());
  }
}

TEST(Integrator, HeatEulerAndCheckIsTheUpdateAndFindsTheFirstAtItsLimit) {
  // The last heat update of a step checks the new psi against the `error`
  // policy's limit of each particle's material. It must change psi exactly as
  // heat_euler does and return the first index at or above its limit, on the
  // calling thread (864 particles) and on the team (16,384).
  const double limit[] = {1.0, 2.0};
  for (const int cells : {6, 16}) {
    testing::System s = kicked_system(cells);
    const std::size_t n = s.store.size();
    for (std::size_t i = 0; i < n; ++i) {
      s.store.material[i] = static_cast<std::int32_t>(i % 2);
      s.store.psi[i] = 0.5 * s.store.psi[i] - 1.0;  // psi in [-1, 0]: well below both limits
    }
    ParticleStore plain = s.store, checked = s.store;
    heat_euler(plain, 0.01);
    EXPECT_EQ(heat_euler_and_check(checked, 0.01, limit), n) << n << " particles, none at a limit";
    EXPECT_TRUE(same_bits(plain.psi, checked.psi)) << n;

    const std::size_t late = n - 1, first = n / 3 + (n / 3) % 2;  // material 1 and material 0
    ParticleStore t = s.store;
    t.heat_rate[late] = 0.0, t.psi[late] = limit[late % 2];                 // at the limit: refused
    t.heat_rate[first] = 100.0, t.psi[first] = limit[0] - 0.5;             // crosses in this update
    t.psi[first - 1] = 1.5, t.heat_rate[first - 1] = 0.0;                  // material 1 below its own 2.0
    t.psi[first - 3] = std::numeric_limits<double>::quiet_NaN();           // left to check_finite
    ParticleStore u = t;
    heat_euler(u, 0.01);
    EXPECT_EQ(heat_euler_and_check(t, 0.01, limit), first) << n;
    EXPECT_TRUE(same_bits(t.psi, u.psi)) << "every particle updated, " << n;
    t.psi[first] = -1.0;
    EXPECT_EQ(heat_euler_and_check(t, 0.0, limit), late) << n;
  }
}

TEST(Integrator, NonFiniteHeatRateInARunStopsItsStep) {
  // A region source of infinite power from t = 2.5 dt: the heat rate of the
  // particles in it turns infinite in the evaluation of step 3, after every
  // pass of the step but velocity Verlet's closing kick, whose probe must
  // catch it; symplectic Euler's separate check must too.
  for (const Scheme scheme : {Scheme::velocity_verlet, Scheme::symplectic_euler}) {
    const testing::System s = testing::fcc_system(5, true);
    IntegratorSettings integrator;
    integrator.scheme = scheme;
    RegionSource source;
    source.centre = 0.5 * (s.box.lo() + s.box.hi());
    source.radius = 1.0;
    source.power = std::numeric_limits<double>::infinity();
    source.start = 2.5 * integrator.dt;
    Environment environment;
    environment.heat.regions.push_back(source);
    Simulation sim(s.store, s.box, PairModel{}, integrator, NeighbourSettings{}, Path::parallel, environment);
    try {
      sim.run(10);
      ADD_FAILURE() << to_string(scheme) << ": the run should have stopped";
    } catch (const NonFiniteError& e) {
      EXPECT_EQ(e.step, 3) << to_string(scheme);
      EXPECT_EQ(e.where.quantity, "heat rate") << to_string(scheme);
      std::size_t first = 0;
      while (first < sim.store().size() && !source.contains(sim.store().position(first))) ++first;
      ASSERT_LT(first, sim.store().size()) << "the source holds a particle";
      EXPECT_EQ(e.where.id, sim.store().id[first]) << to_string(scheme) << ": the first particle in the source";
    }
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
