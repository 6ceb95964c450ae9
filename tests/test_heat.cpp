// The discrete heat equation (6.6, 6.7) against the continuum: decay rates of
// a temperature mode, conservation under the symmetric scaling, and the
// explicit stability limit with heat substeps.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "core/simulation.hpp"
#include "kernels/dispatch.hpp"
#include "systems.hpp"

namespace molten {
namespace {

double sum_psi(const ParticleStore& s) {
  double total = 0.0;
  for (double p : s.psi) total += p;
  return total;
}

TEST(Heat, SymmetricScalingConservesThermalEnergy) {
  // An open, jittered, moving block: n_i differs at the surfaces and changes in time.
  for (HeatScaling scaling : {HeatScaling::symmetric, HeatScaling::seed}) {
    const testing::System s = testing::fcc_system(6, false, 2.0, 0.05, 3, 0.1);
    PairModel model;
    model.heat_scaling = scaling;
    model.material.conductivity = 2.0;
    IntegratorSettings integrator;
    integrator.dt = 0.005;
    Simulation sim(s.store, s.box, model, integrator);
    const double before = sum_psi(sim.store());
    sim.run(200);
    const double drift = std::abs(sum_psi(sim.store()) - before) / before;
    if (scaling == HeatScaling::symmetric) {
      EXPECT_LT(drift, 1e-12);
    } else {
      EXPECT_GT(drift, 1e-6) << "1/n_i differs across a surface, so the seed's form does not conserve";
    }
  }
}

// Amplitude of the cos(q x) mode of theta.
double mode_amplitude(const ParticleStore& s, double q, double specific_heat) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double c = std::cos(q * s.x[i]);
    num += s.psi[i] / (specific_heat * s.mass[i]) * c;
    den += c * c;
  }
  return num / den;
}

// Measured decay rate of theta = 1 + 0.1 cos(q x) on a fixed periodic lattice,
// divided by the continuum rate k q^2 / (sigma m).
double decay_ratio(LatticeKind kind, std::array<int, 3> cells, HeatScaling scaling, int dimension) {
  LatticeSpec spec;
  spec.kind = kind;
  spec.cells = cells;
  ParticleStore store;
  add_lattice(store, spec);
  const Box box = lattice_box(spec);
  PairModel model;
  model.heat_scaling = scaling;
  model.dimension = dimension;
  model.material.conductivity = 4.0;
  model.material.specific_heat = 2.0;
  const double sigma = model.material.specific_heat, k = model.material.conductivity;
  const double q = 2.0 * std::numbers::pi / box.lengths()[0];
  for (std::size_t i = 0; i < store.size(); ++i) {
    store.psi[i] = sigma * store.mass[i] * (1.0 + 0.1 * std::cos(q * store.x[i]));
  }
  IntegratorSettings integrator;
  integrator.mechanics = false;  // particles stay on the lattice: heat only
  const double continuum_rate = k * q * q / sigma;
  integrator.dt = 0.02;
  Simulation sim(store, box, model, integrator);
  EXPECT_FALSE(sim.features().force);
  const double a0 = mode_amplitude(sim.store(), q, sigma);
  const long steps = std::lround(1.0 / continuum_rate / integrator.dt);  // one e-folding
  sim.run(steps);
  const double measured_rate = -std::log(mode_amplitude(sim.store(), q, sigma) / a0) / sim.time();
  return measured_rate / continuum_rate;
}

TEST(Heat, HexagonalSheetModeDecaysAtContinuumRate) {
  // The seed's scaling is exact in 2-D on the hexagonal grid (eq. 6.8).
  EXPECT_NEAR(decay_ratio(LatticeKind::hex_sheet, {48, 3, 1}, HeatScaling::seed, 2), 1.0, 0.02);
  EXPECT_NEAR(decay_ratio(LatticeKind::hex_sheet, {48, 3, 1}, HeatScaling::dimension, 2), 1.0, 0.02);
}

TEST(Heat, FccBlockSeedScalingGivesTwoThirdsDimensionScalingFullRate) {
  // In 3-D any neighbourhood with cubic symmetry turns the r^2/4 factor into
  // (2/3) k lap(theta); r^2/(2d) restores k lap(theta).
  EXPECT_NEAR(decay_ratio(LatticeKind::fcc, {32, 3, 3}, HeatScaling::seed, 3), 2.0 / 3.0, 0.02 * 2.0 / 3.0);
  EXPECT_NEAR(decay_ratio(LatticeKind::fcc, {32, 3, 3}, HeatScaling::dimension, 3), 1.0, 0.02);
}

// The largest |theta - mean| after `steps` of a checkerboard-like noise field.
double run_noise(double dt, int substeps, long steps) {
  LatticeSpec spec;
  spec.kind = LatticeKind::hex_sheet;
  spec.cells = {8, 3, 1};
  ParticleStore store;
  add_lattice(store, spec);
  Random rng(17);
  for (double& p : store.psi) p = 1.0 + rng.uniform(-0.1, 0.1);
  PairModel model;
  model.material.conductivity = 10.0;
  IntegratorSettings integrator;
  integrator.mechanics = false;
  integrator.dt = dt;
  integrator.heat_substeps = substeps;
  Simulation sim(store, lattice_box(spec), model, integrator);
  try {
    sim.run(steps);
  } catch (const NonFiniteError&) {
    return INFINITY;
  }
  const double mean = sum_psi(sim.store()) / static_cast<double>(sim.store().size());
  double worst = 0.0;
  for (double p : sim.store().psi) worst = std::max(worst, std::abs(p - mean));
  return worst;
}

TEST(Heat, StabilityEstimateAndSubsteps) {
  LatticeSpec spec;
  spec.kind = LatticeKind::hex_sheet;
  spec.cells = {8, 3, 1};
  ParticleStore store;
  add_lattice(store, spec);
  PairModel model;
  model.material.conductivity = 10.0;
  IntegratorSettings integrator;
  integrator.mechanics = false;
  const Simulation probe(store, lattice_box(spec), model, integrator);
  const StabilityEstimate est = probe.stability();
  // Equal particles, seed scaling: sigma m r_min^2 / (4 k).
  EXPECT_NEAR(est.dt_heat, 1.0 / 40.0, 1e-12);
  EXPECT_NEAR(est.r_min, 1.0, 1e-12);

  EXPECT_LT(run_noise(0.9 * est.dt_heat, 1, 400), 0.1);           // below the limit: smooths
  EXPECT_GT(run_noise(1.5 * est.dt_heat, 1, 400), 1.0);           // above: the noise grows
  const double dt = 3.0 * est.dt_heat;
  EXPECT_LT(run_noise(dt, est.heat_substeps_for(dt), 200), 0.1);  // substepped: stable again
  EXPECT_EQ(est.heat_substeps_for(dt), 4);
}

TEST(Heat, TheTemperaturesPassFindsOneCapacityOnlyWhereEveryParticleHasIt) {
  // 16,384 particles: the pass runs on the team (streams_in_parallel), so the
  // threads' partial answers are reduced. The kernel takes the records' psi
  // for theta only with the capacity this returns (features.hpp, Capacity).
  const testing::System s = testing::fcc_system(16, true, 2.0);
  PairModel model;
  model.material.specific_heat = 3.0;
  const auto theta_is_eq_6_5 = [&model](const ParticleStore& store) {
    for (std::size_t i = 0; i < store.size(); ++i) {
      const double sigma = store.has_specific_heat() ? store.specific_heat[i] : model.material.specific_heat;
      if (store.theta[i] != store.psi[i] / (sigma * store.mass[i])) return false;
    }
    return true;
  };
  ParticleStore store = s.store;
  for (double& m : store.mass) m = 1.5;
  EXPECT_EQ(update_temperatures(model, store), 4.5);
  EXPECT_TRUE(theta_is_eq_6_5(store));

  // One particle heavier by one ulp, first, inside, or last, is enough.
  for (const std::size_t k : {std::size_t{0}, store.size() / 2 + 3, store.size() - 1}) {
    SCOPED_TRACE(k);
    ParticleStore one = store;
    one.mass[k] = std::nextafter(1.5, 2.0);
    EXPECT_EQ(update_temperatures(model, one), std::nullopt);
    EXPECT_TRUE(theta_is_eq_6_5(one));
  }

  // A specific-heat column: the product sigma_i m_i decides.
  ParticleStore column(OptionalColumns{true, false});
  column.resize(store.size());
  for (std::size_t i = 0; i < column.size(); ++i) {
    column.psi[i] = store.psi[i];
    column.specific_heat[i] = i % 2 == 0 ? 2.0 : 4.0;
    column.mass[i] = i % 2 == 0 ? 2.0 : 1.0;
  }
  EXPECT_EQ(update_temperatures(model, column), 4.0);
  EXPECT_TRUE(theta_is_eq_6_5(column));
  column.specific_heat[store.size() - 1] = 5.0;
  EXPECT_EQ(update_temperatures(model, column), std::nullopt);
  EXPECT_TRUE(theta_is_eq_6_5(column));

  ParticleStore empty;
  EXPECT_EQ(update_temperatures(model, empty), std::nullopt);
}

TEST(Heat, TheKernelRunsOnPsiOnlyWhereOneCapacityAndItsFeaturesAllowIt) {
  // ParallelPairKernel::choose, which operator() runs and `molten info`
  // reports: the Capacity::uniform kernel, with C = sigma m, for one capacity
  // without damping; the gathering kernel otherwise; no capacity without heat.
  const testing::System s = testing::fcc_system(5, true, 1.0);
  PairModel model;
  model.material.specific_heat = 3.0;
  ParticleStore store = s.store;
  for (double& m : store.mass) m = 1.5;
  const KernelFeatures heat = select_features(model, {true, true, false}, false);
  const ParallelPairKernel::Choice one = ParallelPairKernel(model).choose(heat, store);
  EXPECT_EQ(one.features.capacity, Capacity::uniform);
  EXPECT_EQ(one.capacity, 4.5);

  ParticleStore heavier = store;
  heavier.mass[7] = 2.0;
  const ParallelPairKernel::Choice differ = ParallelPairKernel(model).choose(heat, heavier);
  EXPECT_EQ(differ.features.capacity, Capacity::per_particle);
  EXPECT_EQ(differ.capacity, std::nullopt);
  EXPECT_EQ(heavier.theta[7], heavier.psi[7] / 6.0) << "the choice fills theta, as every heat evaluation does";

  PairModel damped = model;
  damped.pair_damping = 0.5;
  const ParallelPairKernel::Choice with_damping =
      ParallelPairKernel(damped).choose(select_features(damped, {true, true, false}, false), store);
  EXPECT_EQ(with_damping.features.capacity, Capacity::per_particle);
  EXPECT_TRUE(with_damping.features.damping);

  const ParallelPairKernel::Choice no_heat =
      ParallelPairKernel(model).choose(select_features(model, {true, false, false}, false), store);
  EXPECT_FALSE(no_heat.features.heat);
  EXPECT_EQ(no_heat.capacity, std::nullopt);
}

TEST(Heat, RunWithoutHeatHasNoHeatKernel) {
  const testing::System s = testing::fcc_system(5, true, 1.0);
  IntegratorSettings integrator;
  integrator.heat = false;
  Simulation sim(s.store, s.box, PairModel{}, integrator);
  EXPECT_FALSE(sim.features().heat);
  EXPECT_TRUE(sim.features().thermoelastic);  // psi is non-zero, so it still softens bonds
  sim.run(10);
  for (double rate : sim.store().heat_rate) ASSERT_EQ(rate, 0.0);
  EXPECT_NEAR(sum_psi(sim.store()), sum_psi(s.store), 1e-12 * sum_psi(s.store));  // reordered, not changed

  testing::System cold = testing::fcc_system(5, true, 0.0);
  Simulation cold_sim(cold.store, cold.box, PairModel{}, integrator);
  EXPECT_FALSE(cold_sim.features().thermoelastic);  // psi zero and frozen: never loaded
}

}  // namespace
}  // namespace molten
