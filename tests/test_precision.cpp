// Mixed precision (features.hpp, Precision::mixed) against the double
// reference: one evaluation for every model variant it covers, trajectories,
// thread-count independence, and a block 1e6 r_o from the origin.
//
// Tolerances: the mixed kernel rounds each pair's force and heat term to float
// (relative 6e-8) and sums them in double, so a particle's force error scales
// with its pair forces, not with the net force. Measured: scaled errors
// (tolerance.hpp, scale 1) of 1.5e-6 to 1.0e-5 where the largest force is 6.4
// to 18 e_o/r_o, i.e. 2.3e-7 to 5.5e-7 of the largest force. The bound is
// 2e-6 of the largest force (a factor 4 over the worst variant); half
// precision anywhere in the pair arithmetic (relative 5e-4) would fail it.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <unordered_map>

#include "core/simulation.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "systems.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::System;

constexpr double kRelativeTolerance = 2e-6;  // of the largest force (or heat rate) in the system

std::vector<std::pair<const char*, PairModel>> covered_variants() {
  std::vector<std::pair<const char*, PairModel>> v;
  v.emplace_back("seed", PairModel{});
  PairModel dim;
  dim.heat_scaling = HeatScaling::dimension;
  v.emplace_back("dimension", dim);
  PairModel sym;
  sym.heat_scaling = HeatScaling::symmetric;
  v.emplace_back("symmetric", sym);
  PairModel sharp;
  sharp.material.weight = WeightKind::none;
  sharp.material.r_c = 1.5;
  v.emplace_back("sharp cutoff", sharp);
  PairModel general;
  general.material.m = 3;
  general.material.n = 6;
  general.material.conductivity = 2.5;
  v.emplace_back("m = 3, n = 6", general);
  PairModel damped;
  damped.pair_damping = 0.7;
  v.emplace_back("pair damping", damped);
  PairModel clamp;
  clamp.material.validity = Validity::clamp;
  v.emplace_back("clamp", clamp);
  PairModel gas;
  gas.material.validity = Validity::gas;
  v.emplace_back("gas", gas);
  return v;
}

struct Errors {
  double force = 0.0, heat = 0.0;  // largest scaled errors
  double largest_force = 0.0, largest_heat = 0.0;
  std::set<std::uint32_t> row_lengths;  // the distinct row lengths of the list evaluated

  [[nodiscard]] bool within_tolerance() const {
    return force < kRelativeTolerance * std::max(largest_force, 1.0) &&
           heat < kRelativeTolerance * std::max(largest_heat, 1.0);
  }
};

// One evaluation of the parallel kernel at `precision` against the reference:
// force + heat unless `force` or `heat` says otherwise (a part not computed
// counts as error 0). `psi_zero`: the system's psi is all zero, so the force
// kernel may leave out the thermoelastic depth. Also records the rows' lengths.
Errors evaluation_errors(const System& system, const PairModel& model, Precision precision, bool force = true,
                         bool heat = true, bool psi_zero = false) {
  ParticleStore par = system.store, ref = system.store;
  NeighbourList list(model.cutoff(), {0.2, 0});
  list.build(par, system.box);
  const KernelFeatures f = select_features(model, {force, heat, false, precision}, psi_zero);
  if (force) {
    EXPECT_EQ(f.thermoelastic, !psi_zero);
  }
  EXPECT_EQ(f.precision, precision);
  const ParallelPairKernel kernel(model);
  kernel(f, system.box, list, par);
  reference::pair_kernel(model, system.box, ref);
  std::unordered_map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < ref.size(); ++i) index[ref.id[i]] = i;
  Errors e;
  for (std::size_t i = 0; i < par.size(); ++i) {
    e.row_lengths.insert(list.count(i));
    const std::size_t k = index.at(par.id[i]);
    for (int a = 0; a < 3 && force; ++a) {
      e.force = std::max(e.force, testing::scaled_error(par.force(i)[a], ref.force(k)[a]));
    }
    if (heat) e.heat = std::max(e.heat, testing::scaled_error(par.heat_rate[i], ref.heat_rate[k]));
    EXPECT_EQ(par.n_neighbours[i], ref.n_neighbours[k]) << "membership is decided in double";
    e.largest_force = std::max(e.largest_force, ref.force(k).norm());
    e.largest_heat = std::max(e.largest_heat, std::abs(ref.heat_rate[k]));
  }
  return e;
}

TEST(MixedPrecision, OneEvaluationAgreesWithTheReferenceForEveryCoveredVariant) {
  const System hot = testing::fcc_system(9, true, 1.5, 0.08);     // 2916 particles
  const System past = testing::fcc_system(8, true, 8.0, 0.08);    // psi past h e_o = 12 in places
  for (const auto& [name, model] : covered_variants()) {
    SCOPED_TRACE(name);
    const System& s = model.material.validity == Validity::error ? hot : past;
    const Errors mixed = evaluation_errors(s, model, Precision::mixed);
    const Errors fp64 = evaluation_errors(s, model, Precision::fp64);
    std::printf("%-14s mixed: force %.3g heat %.3g (largest force %.3g); double: force %.3g heat %.3g\n", name,
                mixed.force, mixed.heat, mixed.largest_force, fp64.force, fp64.heat);
    EXPECT_TRUE(mixed.within_tolerance()) << "force " << mixed.force << ", heat " << mixed.heat;
    EXPECT_GT(mixed.largest_force, 0.1) << "far from equilibrium: the comparison is not vacuous";
    // Float rounding is visible (the mixed kernel really is another kernel), and
    // far above double's.
    EXPECT_GT(mixed.force, 1e-9);
    EXPECT_GT(mixed.force, 100.0 * fp64.force);
  }
}

TEST(MixedPrecision, MassesOtherThanOneAgreeWithTheReference) {
  // Different heat capacities run the mixed kernels that gather theta
  // (features.hpp, Capacity); the test above runs those that take psi.
  // One capacity of 1.5 runs the kernels that take psi with heat_factor / C.
  for (const bool unequal : {true, false}) {
    testing::System hot = testing::fcc_system(9, true, 1.5, 0.08);
    for (std::size_t i = 0; i < hot.store.size(); ++i) {
      hot.store.mass[i] = unequal ? 1.0 + 0.25 * static_cast<double>(i % 4) : 1.5;
    }
    for (const auto& [name, model] : covered_variants()) {
      if (model.material.validity != Validity::error) continue;
      SCOPED_TRACE(name);
      SCOPED_TRACE(unequal ? "unequal masses" : "every mass 1.5");
      const Errors mixed = evaluation_errors(hot, model, Precision::mixed);
      EXPECT_TRUE(mixed.within_tolerance()) << "force " << mixed.force << ", heat " << mixed.heat;
      EXPECT_GT(mixed.largest_heat, 0.01);
      EXPECT_GT(mixed.heat, 1e-12) << "float rounding is visible in the heat rates";
    }
  }
}

TEST(MixedPrecision, ForceOnlyAndHeatOnlyKernelsAgreeWithTheReference) {
  const System hot = testing::fcc_system(9, true, 1.5, 0.08);
  const System cold = testing::fcc_system(9, true, 0.0, 0.08);
  const Errors force_only = evaluation_errors(hot, PairModel{}, Precision::mixed, true, false);
  const Errors heat_only = evaluation_errors(hot, PairModel{}, Precision::mixed, false, true);
  // psi = 0 everywhere: the kernel takes the material's depth e_o, in float.
  const Errors plain_depth = evaluation_errors(cold, PairModel{}, Precision::mixed, true, false, true);
  for (const Errors& e : {force_only, heat_only, plain_depth}) {
    EXPECT_TRUE(e.within_tolerance()) << "force " << e.force << ", heat " << e.heat;
  }
  EXPECT_GT(force_only.force, 1e-9);
  EXPECT_GT(heat_only.heat, 1e-12);
  EXPECT_GT(plain_depth.force, 1e-9);
}

// An FCC crystal (4000 sites) with sites left empty, more of them the nearer
// x is to the box's faces: the kept fraction is 0.03 + 0.97 sin^2(pi x / L),
// so rows hold anything from one or two entries to the full 42. Every row
// length from 1 to 15 occurs for each of eight seeds tried, and from 1 to 31
// for this one (the test checks it).
System thinned_crystal() {
  const System full = testing::fcc_system(10, true, 1.5, 0.08);
  System s;
  s.box = full.box;
  Random rng(19);
  const double L = full.box.lengths()[0], lo = full.box.lo()[0];
  for (std::size_t i = 0; i < full.store.size(); ++i) {
    const double keep = 0.03 + 0.97 * std::pow(std::sin(std::numbers::pi * (full.store.x[i] - lo) / L), 2);
    if (rng.uniform(0.0, 1.0) >= keep) continue;
    ParticleInit p;
    p.position = {full.store.x[i], full.store.y[i], full.store.z[i]};
    p.velocity = {full.store.vx[i], full.store.vy[i], full.store.vz[i]};
    p.psi = full.store.psi[i];
    s.store.add(p);
  }
  return s;
}

// The rows' last, partial step has its own paths: in double one block of N
// pairs (8 under AVX-512, else 4) masked to 1 to N - 1 lanes; in mixed
// precision two blocks, the second the first again when at most N pairs are
// left, else its own, masked. Row lengths 1 to 31 reach each of them with and
// without whole steps before, for either N.
TEST(MixedPrecision, RowsOfEveryShortLengthAgreeWithTheReference) {
  const System s = thinned_crystal();
  const Errors mixed = evaluation_errors(s, PairModel{}, Precision::mixed);
  const std::set<std::uint32_t>& lengths = mixed.row_lengths;
  for (std::uint32_t c = 1; c <= 31; ++c) EXPECT_TRUE(lengths.count(c)) << "no row holds " << c << " entries";
  ASSERT_FALSE(lengths.empty());
  EXPECT_GE(*lengths.rbegin(), 40u) << "the dense side keeps nearly full rows";
  EXPECT_TRUE(mixed.within_tolerance()) << "force " << mixed.force << ", heat " << mixed.heat;
  EXPECT_GT(mixed.largest_force, 0.1);
  const Errors fp64 = evaluation_errors(s, PairModel{}, Precision::fp64);
  EXPECT_LT(fp64.force, 1e-12 * std::max(fp64.largest_force, 1.0));
  EXPECT_LT(fp64.heat, 1e-12 * std::max(fp64.largest_heat, 1.0));
}

TEST(MixedPrecision, IsRefusedForPhysicsItIsNotCompiledFor) {
  PairModel two;
  two.other_materials.push_back(two.material);
  EXPECT_THROW(select_features(two, {true, true, false, Precision::mixed}, false), std::invalid_argument);
  PairModel smooth;
  smooth.heat_weight = HeatWeight::smooth;
  EXPECT_THROW(select_features(smooth, {true, true, false, Precision::mixed}, false), std::invalid_argument);
  // The energy tally is always the double kernel's.
  EXPECT_EQ(select_features(PairModel{}, {true, true, true, Precision::mixed}, false).precision, Precision::fp64);
}

TEST(MixedPrecision, BitwiseIndependentOfThreadCount) {
  const System s = testing::fcc_system(8, true, 1.5, 0.08);
  IntegratorSettings settings;
  settings.precision = Precision::mixed;
  std::vector<ParticleStore> results;
  for (int threads = 1; threads <= 4; ++threads) {
    omp_set_num_threads(threads);
    Simulation sim(s.store, s.box, PairModel{}, settings);
    sim.run(30);
    results.push_back(sim.store());
  }
  for (std::size_t t = 1; t < results.size(); ++t) {
    for (std::size_t i = 0; i < results[0].size(); ++i) {
      ASSERT_EQ(results[t].x[i], results[0].x[i]) << "threads " << t + 1 << ", particle " << i;
      ASSERT_EQ(results[t].psi[i], results[0].psi[i]) << "threads " << t + 1 << ", particle " << i;
    }
  }
}

// Largest position and psi difference of two runs, matched by id.
std::pair<double, double> deviation(const Simulation& a, const Simulation& b) {
  std::unordered_map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < b.store().size(); ++i) index[b.store().id[i]] = i;
  double dx = 0.0, dpsi = 0.0;
  for (std::size_t i = 0; i < a.store().size(); ++i) {
    const std::size_t k = index.at(a.store().id[i]);
    dx = std::max(dx, (a.store().position(i) - b.store().position(k)).norm());
    dpsi = std::max(dpsi, std::abs(a.store().psi[i] - b.store().psi[k]));
  }
  return {dx, dpsi};
}

System shifted(System s, double offset) {
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    s.store.x[i] += offset, s.store.y[i] += offset, s.store.z[i] += offset;
  }
  s.box = Box::open(s.box.lo() + Vec3::Constant(offset), s.box.hi() + Vec3::Constant(offset));
  return s;
}

TEST(MixedPrecision, ABlockFarFromTheOriginKeepsItsAccuracy) {
  // Positions stay double and every difference x_j - x_i is taken in double,
  // so a block 1e6 r_o from the origin loses nothing: float positions there
  // would be rounded to 1e6 * 2^-24 = 0.06 r_o.
  const System near = testing::fcc_system(6, false, 1.5, 0.08);
  const System far = shifted(near, 1e6);
  const Errors at_origin = evaluation_errors(near, PairModel{}, Precision::mixed);
  const Errors away = evaluation_errors(far, PairModel{}, Precision::mixed);
  EXPECT_TRUE(away.within_tolerance()) << "force " << away.force << ", heat " << away.heat;
  // The stated factor: within 2 of the error at the origin (shifting rounds
  // the positions by 1e-10, which only reshuffles the float rounding).
  EXPECT_LT(away.force, 2.0 * at_origin.force);
  EXPECT_LT(away.heat, 2.0 * at_origin.heat + 1e-12);
  EXPECT_LT(evaluation_errors(far, PairModel{}, Precision::fp64).force, 1e-12);

  // 200 steps: mixed against double at 1e6 r_o deviates as little as at the origin.
  IntegratorSettings mixed;
  mixed.precision = Precision::mixed;
  const auto run = [](const System& s, const IntegratorSettings& settings) {
    Simulation sim(s.store, s.box, PairModel{}, settings);
    sim.run(200);
    return sim;
  };
  const auto [dx_origin, dpsi_origin] = deviation(run(near, mixed), run(near, {}));
  const auto [dx_far, dpsi_far] = deviation(run(far, mixed), run(far, {}));
  std::printf("scaled force error at the origin %.3g, at 1e6 r_o %.3g; 200 steps: dx %.3g / %.3g, dpsi %.3g / %.3g\n",
              at_origin.force, away.force, dx_origin, dx_far, dpsi_origin, dpsi_far);
  EXPECT_LT(dx_far, 1e-5);
  EXPECT_LT(dpsi_far, 1e-4);
  EXPECT_LT(dx_far, 3.0 * dx_origin + 1e-9);
  EXPECT_LT(dpsi_far, 3.0 * dpsi_origin + 1e-9);
}

TEST(MixedPrecision, TrajectoryStaysCloseToDouble) {
  // 100 steps of a hot, jittered periodic block. Positions: the float rounding
  // of the forces (~1e-7 relative) grows through the dynamics; measured 8.6e-8,
  // bound 1e-6. psi: the full heat sum jumps when a pair crosses the cutoff
  // (n_i changes by one), and the two runs cross at slightly different steps:
  // one such step is dt k 4/n_i |theta_j - theta_i| / r_c^2 ~ 1e-4; measured 3e-5.
  const System s = testing::fcc_system(8, true, 1.5, 0.08);
  IntegratorSettings mixed;
  mixed.precision = Precision::mixed;
  Simulation a(s.store, s.box, PairModel{}, mixed);
  Simulation b(s.store, s.box, PairModel{});
  a.run(100);
  b.run(100);
  const auto [dx, dpsi] = deviation(a, b);
  std::printf("100 steps: largest |x_mixed - x_double| %.3g, |psi_mixed - psi_double| %.3g\n", dx, dpsi);
  EXPECT_LT(dx, 1e-6);
  EXPECT_LT(dpsi, 1e-4);
  EXPECT_GT(dx, 0.0) << "the mixed run is a different computation";
}

}  // namespace
}  // namespace molten
