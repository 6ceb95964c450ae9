// Stability at the extremes (issue 6; docs/tradeoff.md, "Stability at the
// extremes"): the time step at and far past the mechanical estimate, stiff and
// soft solids with the step taken from the estimate, and conductivities far
// past the explicit heat limit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/simulation.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_reader.hpp"
#include "systems.hpp"

namespace molten {
namespace {

// A cold periodic FCC crystal, 256 particles: r_b = 1.3 r_o keeps it a crystal
// (docs/model.md, "3-D close packing"), psi = 0 and heat off, so E_K + E_P is
// conserved. Velocities scale with sqrt(e_o): every e_o gives the same motion
// in units of the time sqrt(m r_o^2 / e_o).
struct Crystal {
  testing::System system;
  PairModel model;
  IntegratorSettings integrator;
};

Crystal crystal(double e_o = 1.0, double psi = 0.0) {
  Crystal c{testing::fcc_system(4, true, 0.0, 0.02, 7, 0.05 * std::sqrt(e_o)), {}, {}};
  c.system.store.psi.fill(psi);
  c.model.material.r_b = 1.3;
  c.model.material.e_o = e_o;
  c.integrator.heat = false;
  return c;
}

double mechanical_estimate(const Crystal& c) {
  return Simulation(c.system.store, c.system.box, c.model, c.integrator).stability().dt_mechanics;
}

// The largest |E - E0| / |E0| over `steps` steps at dt = fraction * estimate,
// sampled every 10 steps.
double energy_error(Crystal c, double fraction, long steps) {
  c.integrator.dt = fraction * mechanical_estimate(c);
  Simulation sim(c.system.store, c.system.box, c.model, c.integrator);
  const double e0 = sim.energies().mechanical();
  double worst = 0.0;
  for (long s = 0; s < steps; s += 10) {
    sim.run(10);
    worst = std::max(worst, std::abs(sim.energies().mechanical() - e0));
  }
  return worst / std::abs(e0);
}

TEST(StabilityExtremes, AtTheEstimateTheCrystalStaysBounded) {
  // Measured (1000 steps): 2.4e-3 at the estimate, 9.5e-5 at half of it. At
  // the estimate the crystal heats slowly (thermal motion stiffens the
  // compressed bonds); at 1.5 times it the run blows up after about 770 steps.
  EXPECT_LT(energy_error(crystal(), 1.0, 1000), 1e-2);
  EXPECT_LT(energy_error(crystal(), 0.5, 1000), 1e-3);
}

TEST(StabilityExtremes, FarPastTheEstimateTheBlowUpIsCaughtWithinThreeSteps) {
  // Measured: caught at step 3 (3x), 2 (5x) and 1 (10x), while every value is
  // still finite. Without the drift check nothing turned non-finite in 2000
  // steps at 1.3 to 26 times this estimate: the particles flew through each
  // other with energies of 1e9 to 1e20 e_o.
  const Crystal c = crystal();
  const double estimate = mechanical_estimate(c);
  for (const double factor : {3.0, 5.0, 10.0}) {
    SCOPED_TRACE(factor);
    IntegratorSettings fast = c.integrator;
    fast.dt = factor * estimate;
    Simulation sim(c.system.store, c.system.box, c.model, fast);
    try {
      sim.run(3);
      FAIL() << "dt = " << factor << " times the estimate should be caught";
    } catch (const UnstableError& e) {
      const std::string what = e.what();
      EXPECT_LE(e.step, 3);
      EXPECT_EQ(e.where.quantity, "displacement");
      EXPECT_GT(e.where.value, kMaxDriftPerStep);
      EXPECT_NE(what.find("particle id " + std::to_string(e.where.id) + " moved"), std::string::npos) << what;
      EXPECT_NE(what.find("at step " + std::to_string(e.step)), std::string::npos) << what;
      EXPECT_NE(what.find("reduce dt"), std::string::npos) << what;
      EXPECT_FALSE(first_non_finite(sim.store()).has_value()) << "caught before anything overflowed";
    }
  }
}

TEST(StabilityExtremes, StiffAndSoftSolidsConserveEnergyAtHalfTheEstimate) {
  // e_o from 1e-3 to 1e4, and negative psi (-10 h e_o: depth 11 e_o). The
  // estimate scales as 1 / sqrt(depth) and, with the step taken from it, every
  // case conserves like the unit one: no absolute energy scale hides in the
  // engine (measured 9.47e-5 over 500 steps for each e_o, 9.53e-5 at psi < 0).
  const double unit = mechanical_estimate(crystal());
  const double unit_error = energy_error(crystal(), 0.5, 500);
  EXPECT_LT(unit_error, 2e-4);
  for (const double e_o : {1e-3, 1e4}) {
    SCOPED_TRACE(e_o);
    EXPECT_NEAR(mechanical_estimate(crystal(e_o)) * std::sqrt(e_o), unit, 1e-12 * unit);
    EXPECT_NEAR(energy_error(crystal(e_o), 0.5, 500), unit_error, 0.01 * unit_error);
  }
  const Crystal cold = crystal(1.0, -120.0);
  EXPECT_NEAR(mechanical_estimate(cold) * std::sqrt(11.0), unit, 1e-12 * unit);
  EXPECT_LT(energy_error(cold, 0.5, 500), 2e-4);
}

// Two touching 108-particle FCC blocks at temperatures 0 and 1, particles held
// in place, conductivity 25000: dt = 0.01 is about 1000 times the explicit limit.
scene::Scene two_blocks(const std::string& substeps) {
  return scene::read_scene_text(R"(
name = "far_past_the_heat_limit"
[[material]]
r_b = 1.3
conductivity = 25000.0
[[body]]
cells = [3, 3, 3]
temperature = 0.0
[[body]]
cells = [3, 3, 3]
origin = [4.242640687119285, 0, 0]
temperature = 1.0
[heat]
substeps = )" + substeps + R"(
[run]
dt = 0.01
mechanics = false
)",
                                "two_blocks.toml");
}

TEST(StabilityExtremes, AutoSubstepsKeepTheMaximumPrincipleFarPastTheHeatLimit) {
  Simulation sim = scene::build_simulation(two_blocks("\"auto\""));
  const StabilityEstimate est = sim.stability();
  ASSERT_GT(sim.integrator().dt / est.dt_heat, 900.0);
  ASSERT_LE(sim.integrator().dt / sim.integrator().heat_substeps, 0.9 * est.dt_heat);
  // Each substep makes theta_i a convex combination of its neighbours' (h c_i
  // sum_j a_ij <= 0.9), so no temperature leaves [0, 1] and the extremes move
  // only inwards: the discrete maximum principle, to round-off (theta = psi:
  // sigma = m = 1).
  double lo = 0.0, hi = 1.0;
  for (int step = 0; step < 4; ++step) {
    ASSERT_NO_THROW(sim.step());
    const auto [min, max] = std::minmax_element(sim.store().psi.begin(), sim.store().psi.end());
    ASSERT_GE(*min, lo - 1e-12) << "step " << step;
    ASSERT_LE(*max, hi + 1e-12) << "step " << step;
    lo = *min;
    hi = *max;
  }
  EXPECT_LT(hi - lo, 0.5) << "the heat flowed: 4 steps are about 4000 explicit limits";
}

TEST(StabilityExtremes, FixedSubstepsCertainToDivergeAreRefused) {
  // The rule: a heat substep above dt_heat_diverges (2 / the largest c_i sum_j
  // a_ij, about twice the estimate here) grows every field, and the first step
  // refuses it, naming the fix. Between the estimate and that bound the run
  // goes ahead (the estimate is an upper bound on the rate).
  Simulation sim = scene::build_simulation(two_blocks("1"));
  const StabilityEstimate est = sim.stability();
  EXPECT_NEAR(est.dt_heat_diverges / est.dt_heat, 2.0, 0.2);
  try {
    sim.step();
    FAIL() << "1 substep at 1000 times the limit should be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("diverges"), std::string::npos) << what;
    EXPECT_NE(what.find("substeps = \"auto\" (" + std::to_string(est.heat_substeps_for(0.01)) + " here)"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(sim.step_count(), 0);
  double sum = 0.0;
  for (double p : sim.store().psi) sum += p;
  EXPECT_EQ(sum, 108.0) << "refused before any heat moved";
}

}  // namespace
}  // namespace molten
