// The validity policies for e_ij <= 0 (psi at or above h e_o): the gas
// branch's formulas, and blocks heated steadily through the threshold.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/random.hpp"
#include "kernels/pair_formulas.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_reader.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::scaled_error;

TEST(GasBranch, NeverAttractsAndMatchesItsEnergyGradient) {
  const pair::Constants c = pair::Constants::from(PairModel{});
  Random rng(5);
  for (int k = 0; k < 400; ++k) {
    const double r = rng.uniform(0.6, 1.8);
    const double e = rng.uniform(-3.0, -0.01);
    const pair::PairTerms t = pair::thermoelastic_terms<Exponents::m2n4, WeightKind::cubic, Validity::gas>(r * r, e, c.geometry, c);
    ASSERT_LE(t.force_over_r, 0.0) << "r = " << r << ", e = " << e;  // dU/dr <= 0: repulsive
    ASSERT_GE(t.energy, 0.0);
    if (std::abs(r - 1.0) < 1e-3) continue;  // U'' jumps where the cut sits
    const double h = 1e-6;
    const auto energy = [&](double x) {
      return pair::thermoelastic_terms<Exponents::m2n4, WeightKind::cubic, Validity::gas>(x * x, e, c.geometry, c).energy;
    };
    const double fd = (energy(r + h) - energy(r - h)) / (2 * h);
    ASSERT_LT(scaled_error(t.force_over_r * r, fd), 1e-7) << "r = " << r;
  }
  // Beyond r_o the gas term is zero: no long-range repulsion.
  EXPECT_EQ((pair::thermoelastic_terms<Exponents::m2n4, WeightKind::cubic, Validity::gas>(1.44, -1.0, c.geometry, c).energy), 0.0);
}

TEST(GasBranch, ContinuousAcrossTheThreshold) {
  const pair::Constants c = pair::Constants::from(PairModel{});
  for (double r : {0.8, 0.95, 1.2}) {
    const auto at = [&](double e) {
      return pair::thermoelastic_terms<Exponents::m2n4, WeightKind::cubic, Validity::gas>(r * r, e, c.geometry, c);
    };
    EXPECT_NEAR(at(1e-9).energy, at(-1e-9).energy, 1e-8);
    EXPECT_NEAR(at(1e-9).force_over_r, at(-1e-9).force_over_r, 1e-7);
    EXPECT_NEAR(at(0.0).energy, 0.0, 1e-15);
  }
  // Clamp holds the pair at e = 0.
  EXPECT_EQ((pair::thermoelastic_terms<Exponents::m2n4, WeightKind::cubic, Validity::clamp>(0.81, -2.0, c.geometry, c).force_over_r),
            0.0);
}

// A block heated by a region source through h e_o = 12 (psi per particle grows
// by about 0.1 per time unit).
scene::Scene heated_block(const char* policy) {
  std::string text = R"(
name = "through_the_threshold"
[[material]]
r_b = 1.3
conductivity = 1.0
validity = ")" + std::string(policy) + R"("
[[body]]
cells = [5, 5, 5]
temperature = 10.0
jitter = 0.02
[forces]
pair_damping = 0.2
[[source]]
name = "burner"
shape = "box"
centre = [3.5, 3.5, 3.5]
size = [20, 20, 20]
power = 50.0
[run]
dt = 0.01
steps = 4000
)";
  return scene::read_scene_text(text, "threshold.toml");
}

TEST(ValidityPolicy, ErrorStopsNamingParticleStepAndValue) {
  Simulation sim = scene::build_simulation(heated_block("error"));
  try {
    sim.run(4000);
    FAIL() << "psi should have crossed h e_o";
  } catch (const ValidityError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("particle id " + std::to_string(e.id)), std::string::npos) << what;
    EXPECT_NE(what.find("at step " + std::to_string(e.step)), std::string::npos) << what;
    EXPECT_NE(what.find("h e_o = 12"), std::string::npos) << what;
    EXPECT_GT(e.step, 100);
  }
}

TEST(ValidityPolicy, ErrorNamesTheFirstParticleAtTheFirstStepPastTheLimit) {
  // The step's last heat update checks psi as it writes it (heat_euler_and_check).
  // The run must stop at the first step after which some psi >= h e_o = 12,
  // naming the lowest-index such particle, with one heat update per step and
  // with three.
  for (const int substeps : {1, 3}) {
    SCOPED_TRACE(std::to_string(substeps) + " heat substeps");
    scene::Scene s = heated_block("error");
    s.integrator.heat_substeps = substeps;
    s.auto_heat_substeps = false;
    Simulation sim = scene::build_simulation(s);
    const auto first_at_limit = [&] {
      const auto& psi = sim.store().psi;
      return static_cast<std::size_t>(std::find_if(psi.begin(), psi.end(), [](double p) { return p >= 12.0; }) -
                                      psi.begin());
    };
    long stopped = -1;
    while (stopped < 0 && sim.step_count() < 4000) {
      ASSERT_EQ(first_at_limit(), sim.store().size()) << "every psi below h e_o after step " << sim.step_count();
      const long before = sim.step_count();
      try {
        sim.step();
      } catch (const ValidityError& e) {
        stopped = before;
        EXPECT_EQ(e.step, before + 1);
        const std::size_t i = first_at_limit();
        ASSERT_LT(i, sim.store().size()) << "the store holds the psi that broke the limit";
        EXPECT_EQ(e.id, sim.store().id[i]);
      }
    }
    EXPECT_GT(stopped, 100) << "psi should have crossed h e_o within 4000 steps";
  }
}

TEST(ValidityPolicy, ClampAndGasHeatThroughWithoutBlowingUp) {
  for (const char* policy : {"clamp", "gas"}) {
    SCOPED_TRACE(policy);
    Simulation sim = scene::build_simulation(heated_block(policy));
    double largest_speed = 0.0;
    for (int k = 0; k < 40; ++k) {
      ASSERT_NO_THROW(sim.run(100));
      for (std::size_t i = 0; i < sim.store().size(); ++i) largest_speed = std::max(largest_speed, sim.store().velocity(i).norm());
    }
    double psi_min = 1e9;
    for (double p : sim.store().psi) psi_min = std::min(psi_min, p);
    EXPECT_GT(psi_min, 12.0) << "every particle should be past the threshold";
    // Bonds fade continuously and nothing is pushed hard: the block drifts apart slowly.
    EXPECT_LT(largest_speed, 2.0);
  }
}

TEST(ValidityPolicy, StartsNearAtAndPastTheThreshold) {
  // Uniform psi = f h e_o (the source removed): the conduction rate is exactly
  // zero, so psi and with it every depth e_ij stay as started and E_K + E_P is
  // conserved. f = 0.99 leaves bonds of 0.01 e_o, f = 1 none, f = 1.01 and 2
  // invert them (gas: a repulsive core of depth 0.01 and 1 e_o).
  for (const char* policy : {"error", "clamp", "gas"}) {
    for (const double f : {0.99, 1.0, 1.01, 2.0}) {
      SCOPED_TRACE(std::string(policy) + " at " + std::to_string(f) + " h e_o");
      scene::Scene s = heated_block(policy);
      s.environment.heat.regions.clear();
      s.model.pair_damping = 0.0;
      s.bodies.front().psi = f * 12.0;
      if (std::string(policy) == "error" && f >= 1.0) {
        try {
          scene::build_simulation(s);
          FAIL() << "a start at or past h e_o is refused under `error`";
        } catch (const ValidityError& e) {
          EXPECT_EQ(e.step, 0);
          EXPECT_NE(std::string(e.what()).find("particle id " + std::to_string(e.id)), std::string::npos);
        }
        continue;
      }
      Simulation sim = scene::build_simulation(s);
      const double e0 = sim.energies().mechanical();
      double largest_speed = 0.0;
      for (int k = 0; k < 10; ++k) {
        ASSERT_NO_THROW(sim.run(50));
        for (std::size_t i = 0; i < sim.store().size(); ++i) largest_speed = std::max(largest_speed, sim.store().velocity(i).norm());
      }
      // Measured over the 500 steps: |dE| 2.7e-6 e_o below the threshold, 0
      // where clamp leaves no bond, 3.0e-4 e_o for the gas at 2 h e_o (its cut
      // at r_o, where U'' jumps, is where the lattice sits); speeds below 0.15.
      EXPECT_LT(std::abs(sim.energies().mechanical() - e0), 1e-3) << "bounded: no energy created";
      EXPECT_LT(largest_speed, 0.5);
      EXPECT_LT(std::abs(sim.store().psi[0] - f * 12.0), 1e-12) << "psi stays where it started";
    }
  }
}

TEST(ValidityPolicy, NegativePsiStiffensAndStaysStable) {
  scene::Scene cold = heated_block("error");
  cold.environment.heat.regions.clear();
  cold.model.pair_damping = 0.0;    // NVE, so the energy can be checked
  cold.bodies.front().psi = -12.0;  // e = e_o + 1 = 2: twice as stiff
  scene::Scene warm = cold;
  warm.bodies.front().psi = 0.0;
  Simulation stiff = scene::build_simulation(cold);
  Simulation soft = scene::build_simulation(warm);
  EXPECT_NEAR(stiff.stability().dt_mechanics / soft.stability().dt_mechanics, 1.0 / std::sqrt(2.0), 0.02);
  const double e0 = stiff.energies().mechanical();
  stiff.run(500);
  EXPECT_LT(std::abs(stiff.energies().mechanical() - e0), 1e-4 * std::abs(e0)) << "conserved: no blow-up";
}

}  // namespace
}  // namespace molten
