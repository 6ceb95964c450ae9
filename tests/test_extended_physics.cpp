// The extended physics of docs/model.md against the reference path and finite
// differences: several materials with mixing rules, thermal expansion (6.15),
// per-particle and tensor conduction, the smooth heat weight. Registered at
// 1-4 OpenMP threads. Tolerances as in test_parallel_vs_reference.cpp: one
// evaluation to 1e-12 (scaled, scale 1), 100-step trajectories to 1e-9.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>

#include "core/random.hpp"
#include "core/simulation.hpp"
#include "core/stability.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "systems.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::System;

Material second_material() {
  Material m;
  m.e_o = 2.0;
  m.r_o = 1.1;
  m.r_a = 1.1;
  m.r_b = 1.8;
  m.h = 10.0;
  m.conductivity = 3.0;
  m.specific_heat = 2.0;
  m.expansion = 0.01;
  return m;
}

// A copy of `from` with the optional columns, materials assigned at random
// (probability 1/2 each), and sigma_i, k_i from the particles' materials or at random.
ParticleStore with_materials(const ParticleStore& from, const PairModel& model, bool random_k) {
  const bool two = model.material_count() > 1;
  ParticleStore to(OptionalColumns{two, two || random_k});
  Random rng(11);
  for (std::size_t i = 0; i < from.size(); ++i) {
    const std::int32_t material = two && rng.uniform(0.0, 1.0) < 0.5 ? 1 : 0;
    to.add({from.position(i), from.velocity(i), from.mass[i], from.psi[i], material});
    const Material& m = model.material_at(static_cast<std::size_t>(material));
    if (to.has_specific_heat()) to.specific_heat[i] = m.specific_heat;
    if (to.has_conductivity()) to.conductivity[i] = random_k ? rng.uniform(0.5, 2.0) : m.conductivity;
  }
  return to;
}

struct Variant {
  const char* name;
  PairModel model;
  bool random_k = false;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  PairModel two;
  two.material.r_b = 1.6;
  two.other_materials.push_back(second_material());
  two.heat_scaling = HeatScaling::dimension;
  v.push_back({"two materials", two});
  PairModel expanding;
  expanding.material.expansion = 0.02;
  v.push_back({"expansion", expanding});
  PairModel tensor;
  tensor.material.conductivity_tensor = ConductivityTensor{3.0, 1.0, 2.0, 0.5, 0.0, 0.2};
  v.push_back({"tensor conduction", tensor});
  PairModel smooth;
  smooth.heat_weight = HeatWeight::smooth;
  v.push_back({"smooth heat weight", smooth});
  v.push_back({"per-particle k", PairModel{}, true});
  PairModel everything = two;
  everything.heat_weight = HeatWeight::smooth;
  everything.pair_damping = 0.3;
  everything.material.m = 3;
  everything.material.n = 6;
  everything.other_materials[0].m = 3;
  everything.other_materials[0].n = 6;
  v.push_back({"two materials, smooth, damped, m = 3, n = 6", everything});
  return v;
}

void compare_one_evaluation(const System& system, const Variant& variant) {
  SCOPED_TRACE(variant.name);
  ParticleStore par = with_materials(system.store, variant.model, variant.random_k), ref = par;
  NeighbourList list(variant.model.cutoff(), {0.2, 0});
  list.build(par, system.box);
  const ParallelPairKernel kernel(variant.model);
  const KernelFeatures f = select_features(variant.model, {true, true, true}, false, par.has_conductivity());
  EXPECT_TRUE(f.extended());
  const KernelResult rp = kernel(f, system.box, list, par);
  const KernelResult rr = reference::pair_kernel(variant.model, system.box, ref);

  double largest_force = 0.0, largest_heat = 0.0;
  for (std::size_t i = 0; i < par.size(); ++i) {
    ASSERT_EQ(par.id[i], ref.id[i]);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR_SCALED(par.force(i)[a], ref.force(i)[a], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(par.heat_rate[i], ref.heat_rate[i], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(par.n_neighbours[i], ref.n_neighbours[i], 1e-12, 1.0);
    largest_force = std::max(largest_force, ref.force(i).norm());
    largest_heat = std::max(largest_heat, std::abs(ref.heat_rate[i]));
  }
  EXPECT_NEAR_SCALED(rp.potential_energy, rr.potential_energy, 1e-12, 1.0);
  EXPECT_GT(largest_force, 0.1);
  EXPECT_GT(largest_heat, 0.01);
}

TEST(ExtendedPhysics, ParallelMatchesReferencePeriodic) {
  const System s = testing::fcc_system(7, true, 1.5, 0.08);  // 1372 particles
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ExtendedPhysics, ParallelMatchesReferenceOpen) {
  const System s = testing::fcc_system(7, false, 1.5, 0.08);
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ExtendedPhysics, ParallelMatchesReferencePastTheValidityLimit) {
  // psi up to 16: some mixed pairs have e_ij < 0, under clamp and gas.
  const System s = testing::fcc_system(6, true, 8.0, 0.08);
  for (Validity validity : {Validity::clamp, Validity::gas}) {
    Variant v = variants()[0];
    v.model.material.validity = validity;
    v.model.other_materials[0].validity = validity;
    v.model.other_materials[0].expansion = 0.02;
    compare_one_evaluation(s, v);
  }
}

TEST(ExtendedPhysics, ForceIsTheEnergyGradientAtFrozenPsi) {
  // Mixed pairs with expansion: r_o, r_a, r_b scale with the pair's psi,
  // which is held fixed, so F = -grad E_P exactly. The cubic weight is only
  // C1 at r_a, so a pair within h of it adds O(h) to the central difference:
  // hence 1e-6 rather than the 1e-7 of smooth pairs.
  const Variant v = variants()[0];
  System s = testing::fcc_system(3, false, 2.0, 0.1);
  ParticleStore base = with_materials(s.store, v.model, false);
  ParticleStore forces = base;
  reference::pair_kernel(v.model, s.box, forces);
  const double h = 1e-6;
  Random rng(4);
  double largest = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    const auto i = static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(base.size() - 1)));
    for (int a = 0; a < 3; ++a) {
      ParticleStore plus = base, minus = base;
      AlignedBuffer<double>& cp = a == 0 ? plus.x : a == 1 ? plus.y : plus.z;
      AlignedBuffer<double>& cm = a == 0 ? minus.x : a == 1 ? minus.y : minus.z;
      cp[i] += h;
      cm[i] -= h;
      const double fd = -(reference::pair_kernel(v.model, s.box, plus).potential_energy -
                          reference::pair_kernel(v.model, s.box, minus).potential_energy) /
                        (2.0 * h);
      EXPECT_NEAR_SCALED(forces.force(i)[a], fd, 1e-6, 1.0) << "particle " << i << ", axis " << a;
      largest = std::max(largest, std::abs(fd));
    }
  }
  EXPECT_GT(largest, 0.1);
}

TEST(ExtendedPhysics, APlainSceneRunsNoExtendedCode) {
  // A scene pays only for what it uses: one material, no expansion, uniform k.
  const KernelFeatures plain = select_features(PairModel{}, {true, true, false}, false, false);
  EXPECT_FALSE(plain.extended());
  EXPECT_EQ(plain.pairing, Pairing::uniform);
  EXPECT_EQ(plain.conduction, Conduction::uniform);
  EXPECT_EQ(plain.heat_weight, HeatWeight::full);
  // Each extended field is switched on by its own model setting only.
  const std::vector<Variant> v = variants();
  EXPECT_EQ(select_features(v[0].model, {true, true, false}, false, true).pairing, Pairing::mixed);
  EXPECT_EQ(select_features(v[1].model, {true, true, false}, false, false).pairing, Pairing::mixed);
  EXPECT_EQ(select_features(v[2].model, {true, true, false}, false, false).conduction, Conduction::tensor);
  EXPECT_EQ(select_features(v[2].model, {true, true, false}, false, false).pairing, Pairing::uniform);
  EXPECT_EQ(select_features(v[3].model, {true, true, false}, false, false).heat_weight, HeatWeight::smooth);
  EXPECT_EQ(select_features(v[4].model, {true, true, false}, false, true).conduction, Conduction::per_particle);
  // Without heat, the heat-side fields fold away.
  const KernelFeatures force_only = select_features(v[3].model, {true, false, false}, false, true);
  EXPECT_EQ(force_only.heat_weight, HeatWeight::full);
  EXPECT_EQ(force_only.conduction, Conduction::uniform);
}

// The stability bounds as a plain loop over each listed pair, written from
// core/stability.hpp's definitions, to check the estimate's vectorised rows.
StabilityEstimate plain_estimate(const ParticleStore& s, const Box& box, const PairModel& model,
                                 const NeighbourList& list) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::MixingTable table = pair::MixingTable::from(model);
  const Material& p = model.material;
  const double m = p.m, n = p.n;
  const auto c_of = [&](std::size_t i) {
    return 1.0 / ((s.has_specific_heat() ? s.specific_heat[i] : p.specific_heat) * s.mass[i]);
  };
  double omega2 = 0.0, lambda = 0.0, diagonal = 0.0, r2_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    double mech = 0.0, heat = 0.0, rate = 0.0;
    for (std::uint32_t k = 0; k < list.count(i); ++k) {
      const std::uint32_t j = list.neighbour(i, k);
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const double r2 = d.squaredNorm(), r = std::sqrt(r2);
      const pair::PairCoefficients pc =
          pair::coefficients_for(model.mixed_pairs(), c, table, s.material[i], s.material[j], s.psi[i], s.psi[j]);
      const pair::Geometry& g = pc.geometry;
      if (!(r2 < g.cutoff2)) continue;
      r2_min = std::min(r2_min, r2);
      const double sr = g.r_o / r, sm = std::pow(sr, m), sn = std::pow(sr, n);
      const double phi = (m * sn - n * sm) / (n - m);
      const double d1 = m * n * (sm - sn) / ((n - m) * r);
      const double d2 = m * n * ((n + 1) * sn - (m + 1) * sm) / ((n - m) * r2);
      double w = 1.0, dw = 0.0, ddw = 0.0;
      if (p.weight == WeightKind::cubic) {
        const double width = 1.0 / g.inv_width, t = std::clamp((r - g.r_a) / width, 0.0, 1.0);
        w = 2.0 * t * t * t - 3.0 * t * t + 1.0;
        dw = 6.0 * t * (t - 1.0) / width;
        if (r > g.r_a * (1.0 - 1e-9) && t < 1.0) ddw = (12.0 * t - 6.0) / (width * width);
      }
      const double e = (pc.two_h_e_o - s.psi[i] - s.psi[j]) * pc.inv_2h;
      const double kappa = std::abs(e) * (std::abs(ddw * phi + 2.0 * dw * d1 + w * d2) + std::abs(dw * phi + w * d1) / r);
      mech += kappa * (1.0 / s.mass[i] + 1.0 / std::sqrt(s.mass[i] * s.mass[j]));
      const double norm = model.heat_scaling == HeatScaling::symmetric
                              ? 2.0 / (s.n_neighbours[i] + s.n_neighbours[j])
                              : 1.0 / s.n_neighbours[i];
      double k_ij = p.conductivity, k_upper = p.conductivity;
      if (p.conductivity_tensor) {
        k_ij = p.conductivity_tensor->along(d[0], d[1], d[2]) / r2;
        k_upper = p.conductivity_tensor->bound();
      } else if (s.has_conductivity()) {
        k_ij = k_upper = 2.0 * s.conductivity[i] * s.conductivity[j] / (s.conductivity[i] + s.conductivity[j]);
      }
      const double a = c.geometric_factor * (model.heat_weight == HeatWeight::smooth ? w : 1.0) * norm / r2;
      heat += a * k_upper * (c_of(i) + c_of(j));
      rate += a * k_ij;
    }
    omega2 = std::max(omega2, mech);
    lambda = std::max(lambda, heat);
    diagonal = std::max(diagonal, c_of(i) * rate);
  }
  return {2.0 / std::sqrt(omega2), 2.0 / lambda, 2.0 / diagonal, std::sqrt(r2_min)};
}

TEST(ExtendedPhysics, StabilityEstimateMatchesAPlainSumOverPairs) {
  // Every instantiation of the estimate's rows: m = 2, n = 4 or general
  // exponents; one material, or mixed pairs (two materials, or one with
  // thermal expansion); uniform, per-particle or tensor k (two materials
  // always carry the k column, so their pairs run per-particle k). Also the
  // plain cutoff without the weight, unequal masses, the seed, dimension and
  // symmetric norms and the smooth heat weight. The bounds agree to 1e-12
  // relative (the same sums in another order, with divisions where the rows
  // multiply by reciprocals) and r_min to 1e-15 (r^2 is rounded differently).
  const ConductivityTensor tensor{3.0, 1.0, 2.0, 0.5, 0.0, 0.2};
  std::vector<Variant> all = variants();
  PairModel symmetric;
  symmetric.heat_scaling = HeatScaling::symmetric;
  all.push_back({"symmetric norm", symmetric});
  PairModel plain_cutoff;
  plain_cutoff.material.weight = WeightKind::none;
  all.push_back({"no weight, sharp cutoff", plain_cutoff});
  PairModel general;
  general.material.m = 6;
  general.material.n = 12;
  all.push_back({"m = 6, n = 12", general});
  PairModel general_tensor = general;
  general_tensor.material.conductivity_tensor = tensor;
  all.push_back({"m = 6, n = 12, tensor", general_tensor});
  all.push_back({"m = 6, n = 12, per-particle k", general, true});
  PairModel expanding_tensor;
  expanding_tensor.material.expansion = 0.02;
  expanding_tensor.material.conductivity_tensor = tensor;
  all.push_back({"expansion, tensor", expanding_tensor});
  PairModel general_expanding = general;
  general_expanding.material.expansion = 0.02;
  all.push_back({"m = 6, n = 12, expansion", general_expanding});
  PairModel general_expanding_tensor = general_expanding;
  general_expanding_tensor.material.conductivity_tensor = tensor;
  all.push_back({"m = 6, n = 12, expansion, tensor", general_expanding_tensor});

  std::set<std::tuple<bool, bool, Conduction>> paths;  // (m = 2 and n = 4, mixed pairs, conduction)
  for (const bool periodic : {true, false}) {
    const System system = testing::fcc_system(6, periodic, 1.5, 0.08);
    for (const Variant& v : all) {
      SCOPED_TRACE(std::string(v.name) + (periodic ? ", periodic" : ", open"));
      ParticleStore store = with_materials(system.store, v.model, v.random_k);
      const Material& p = v.model.material;
      paths.insert({p.m == 2 && p.n == 4, v.model.mixed_pairs(), conduction_for(v.model, store.has_conductivity())});
      Random rng(5);
      for (std::size_t i = 0; i < store.size(); ++i) store.mass[i] = rng.uniform(0.5, 2.0);
      NeighbourList list(v.model.cutoff(), {0.2, 0});
      list.build(store, system.box);
      const ParallelPairKernel kernel(v.model);
      kernel(select_features(v.model, {true, true, false}, false, store.has_conductivity()), system.box, list, store);
      const StabilityEstimate got = estimate_stability(store, system.box, v.model, list);
      const StabilityEstimate want = plain_estimate(store, system.box, v.model, list);
      ASSERT_TRUE(std::isfinite(want.dt_mechanics) && std::isfinite(want.dt_heat) && std::isfinite(want.dt_heat_diverges));
      EXPECT_NEAR(got.dt_mechanics / want.dt_mechanics, 1.0, 1e-12);
      EXPECT_NEAR(got.dt_heat / want.dt_heat, 1.0, 1e-12);
      EXPECT_NEAR(got.dt_heat_diverges / want.dt_heat_diverges, 1.0, 1e-12);
      EXPECT_NEAR(got.r_min / want.r_min, 1.0, 1e-15);
    }
  }
  EXPECT_EQ(paths.size(), 12u);  // 2 exponent paths x one or mixed x 3 conductions
}

TEST(ExtendedPhysics, TwoMaterialTrajectoryMatchesReference) {
  const Variant v = variants()[0];
  const System s = testing::fcc_system(5, true, 1.5, 0.05, 9, 0.2);  // 500 particles
  const ParticleStore store = with_materials(s.store, v.model, false);
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  Simulation par(store, s.box, v.model, integrator, {0.2, 5}, Path::parallel);
  Simulation ref(store, s.box, v.model, integrator, {0.2, 5}, Path::reference);
  par.run(100);
  ref.run(100);
  std::unordered_map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < ref.store().size(); ++i) index[ref.store().id[i]] = i;
  double dx = 0.0, dpsi = 0.0;
  for (std::size_t i = 0; i < par.store().size(); ++i) {
    const std::size_t k = index.at(par.store().id[i]);
    dx = std::max(dx, s.box.minimum_image(par.store().position(i) - ref.store().position(k)).cwiseAbs().maxCoeff());
    dpsi = std::max(dpsi, std::abs(par.store().psi[i] - ref.store().psi[k]));
    EXPECT_EQ(par.store().material[i], ref.store().material[k]);
  }
  EXPECT_LT(dx, 1e-9);
  EXPECT_LT(dpsi, 1e-9);
  EXPECT_GT(par.neighbours().builds(), 1);
}

}  // namespace
}  // namespace molten
