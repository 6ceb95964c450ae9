// Half lists (NeighbourSettings::half) and their kernel (pair_kernel_half.hpp):
// the list holds each pair of the full list once; one evaluation agrees with
// the reference path; a trajectory follows the full list's; a run repeats
// bitwise at one thread count; what a half list does not serve is refused.
// Registered at 1, 2, 3 and 4 OpenMP threads (tests/CMakeLists.txt).
//
// Tolerances are the full list's (test_parallel_vs_reference.cpp): one
// evaluation to 1e-12 (scaled, scale 1), 100-step trajectories to 1e-9.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/scene/scene_reader.hpp"
#include "core/simulation.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "pair_variants.hpp"
#include "systems.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::System;

NeighbourSettings half_settings() {
  NeighbourSettings s{0.2, 0};
  s.half = true;
  return s;
}

TEST(HalfList, HoldsEachPairOfTheFullListOnce) {
  const System s = testing::fcc_system(7, true, 1.5, 0.08);
  ParticleStore full_store = s.store, half_store = s.store;
  const PairModel model;
  NeighbourList full(model.cutoff(), {0.2, 0});
  NeighbourList half(model.cutoff(), half_settings());
  full.build(full_store, s.box);
  half.build(half_store, s.box);
  std::set<std::pair<std::uint32_t, std::uint32_t>> from_full, from_half;
  for (std::size_t i = 0; i < full.size(); ++i) {
    for (std::uint32_t k = 0; k < full.count(i); ++k) {
      const std::uint32_t j = full.neighbour(i, k);
      from_full.emplace(std::min<std::uint32_t>(i, j), std::max<std::uint32_t>(i, j));
    }
    for (std::uint32_t k = 0; k < half.count(i); ++k) {
      const std::uint32_t j = half.neighbour(i, k);
      EXPECT_GT(j, i) << "a half row lists only higher indices";
      from_half.emplace(i, j);
    }
  }
  EXPECT_EQ(half.pair_entries() * 2, full.pair_entries());
  EXPECT_EQ(from_half.size(), half.pair_entries()) << "no pair twice";
  EXPECT_EQ(from_half, from_full);
  EXPECT_GT(full.pair_entries(), 30 * full.size());
}

using testing::Variant;

// The full-list variants a half list serves (not the symmetric norm), and the
// clamp and gas branches.
std::vector<Variant> covered_variants() {
  std::vector<Variant> v;
  for (const Variant& x : testing::variants()) {
    if (x.model.heat_scaling != HeatScaling::symmetric) v.push_back(x);
  }
  for (Validity validity : {Validity::clamp, Validity::gas}) {
    PairModel m;
    m.material.validity = validity;
    v.push_back({validity == Validity::clamp ? "clamp" : "gas", m});
  }
  return v;
}

// One evaluation on a half list against the reference, for the request given.
void compare_with_reference(const System& system, const Variant& variant, KernelRequest request) {
  SCOPED_TRACE(variant.name);
  ParticleStore par = system.store, ref = system.store;
  NeighbourList list(variant.model.cutoff(), half_settings());
  list.build(par, system.box);
  const ParallelPairKernel kernel(variant.model);
  const KernelResult rp = kernel(select_features(variant.model, request, false), system.box, list, par);
  const KernelResult rr = reference::pair_kernel(variant.model, system.box, ref);
  ASSERT_EQ(par.size(), ref.size());
  double largest_force = 0.0, largest_heat = 0.0;
  for (std::size_t i = 0; i < par.size(); ++i) {
    ASSERT_EQ(par.id[i], ref.id[i]);
    if (request.force) {
      for (int a = 0; a < 3; ++a) EXPECT_NEAR_SCALED(par.force(i)[a], ref.force(i)[a], 1e-12, 1.0);
    }
    if (request.heat) EXPECT_NEAR_SCALED(par.heat_rate[i], ref.heat_rate[i], 1e-12, 1.0);
    EXPECT_EQ(par.n_neighbours[i], ref.n_neighbours[i]);
    largest_force = std::max(largest_force, ref.force(i).norm());
    largest_heat = std::max(largest_heat, std::abs(ref.heat_rate[i]));
  }
  if (request.energy) EXPECT_NEAR_SCALED(rp.potential_energy, rr.potential_energy, 1e-12, 1.0);
  EXPECT_GT(largest_force, 0.1);
  EXPECT_GT(largest_heat, 0.01);
}

TEST(HalfList, OneEvaluationMatchesTheReference) {
  // psi up to 16 > h e_o = 12 reaches the clamp and gas branches.
  const System periodic = testing::fcc_system(8, true, 8.0, 0.08);
  const System open = testing::fcc_system(8, false, 1.5, 0.08);
  for (const Variant& v : covered_variants()) {
    compare_with_reference(periodic, v, {true, true, true});
    if (v.model.material.validity == Validity::error) compare_with_reference(open, v, {true, true, true});
  }
}

TEST(HalfList, ForceOnlyAndHeatOnlyMatchTheReference) {
  const System s = testing::fcc_system(7, true, 1.5, 0.08);
  const Variant seed{"seed", PairModel{}};
  compare_with_reference(s, seed, {true, false, false});
  compare_with_reference(s, seed, {false, true, false});
}

TEST(HalfList, NoForceOrHeatIsLeftFromTheLastCall) {
  // The per-thread sums are zeroed behind their read: a second call on other
  // positions gives what a fresh kernel gives.
  const System a = testing::fcc_system(7, true, 1.5, 0.08, 3);
  const System b = testing::fcc_system(7, true, 1.5, 0.08, 5);
  const PairModel model;
  const KernelFeatures f = select_features(model, {true, true, false}, false);
  ParticleStore sa = a.store, sb = b.store;
  NeighbourList la(model.cutoff(), half_settings()), lb(model.cutoff(), half_settings());
  la.build(sa, a.box);
  lb.build(sb, b.box);
  ParticleStore fresh = sb;  // positions as the build wrapped them
  const ParallelPairKernel reused(model);
  reused(f, a.box, la, sa);
  reused(f, b.box, lb, sb);
  const ParallelPairKernel new_kernel(model);
  new_kernel(f, b.box, lb, fresh);
  for (std::size_t i = 0; i < sb.size(); ++i) {
    ASSERT_EQ(sb.force(i), fresh.force(i)) << "particle " << i;
    ASSERT_EQ(sb.heat_rate[i], fresh.heat_rate[i]) << "particle " << i;
  }
}

TEST(HalfList, TrajectoryFollowsTheFullListAndRepeatsBitwise) {
  const System s = testing::fcc_system(7, true, 1.5, 0.05, 9, 0.2);  // 1372 particles
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  NeighbourSettings half = half_settings();
  half.reorder_every = 5;
  Simulation full(s.store, s.box, PairModel{}, integrator, {0.2, 5}, Path::parallel);
  Simulation first(s.store, s.box, PairModel{}, integrator, half, Path::parallel);
  Simulation second(s.store, s.box, PairModel{}, integrator, half, Path::parallel);
  full.run(100);
  first.run(100);
  second.run(100);
  EXPECT_GT(first.neighbours().builds(), 1) << "the list should have been rebuilt and reordered";
  const ParticleStore &f = full.store(), &h = first.store(), &again = second.store();
  std::unordered_map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < f.size(); ++i) index[f.id[i]] = i;
  double dx = 0.0, dv = 0.0, dpsi = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const std::size_t k = index.at(h.id[i]);
    dx = std::max(dx, full.box().minimum_image(f.position(k) - h.position(i)).cwiseAbs().maxCoeff());
    dv = std::max(dv, (f.velocity(k) - h.velocity(i)).cwiseAbs().maxCoeff());
    dpsi = std::max(dpsi, std::abs(f.psi[k] - h.psi[i]));
    moved = std::max(moved, f.velocity(k).norm());
    ASSERT_EQ(h.id[i], again.id[i]) << "the same thread count repeats bitwise";
    ASSERT_EQ(h.position(i), again.position(i));
    ASSERT_EQ(h.velocity(i), again.velocity(i));
    ASSERT_EQ(h.psi[i], again.psi[i]);
  }
  EXPECT_LT(dx, 1e-9);
  EXPECT_LT(dv, 1e-9);
  EXPECT_LT(dpsi, 1e-9);
  EXPECT_GT(moved, 0.05);
  EXPECT_NEAR_SCALED(first.energies().potential, full.energies().potential, 1e-9, 1.0);
  // Estimated on a full list of the current positions, which differ by round-off.
  EXPECT_NEAR(first.stability().dt_mechanics / full.stability().dt_mechanics, 1.0, 1e-6);
}

TEST(HalfList, WhatItDoesNotServeIsRefused) {
  const System s = testing::fcc_system(5, true, 1.5, 0.05);
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  PairModel symmetric;
  symmetric.heat_scaling = HeatScaling::symmetric;
  try {
    Simulation sim(s.store, s.box, symmetric, integrator, half_settings(), Path::parallel);
    ADD_FAILURE() << "the symmetric norm on a half list was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("half = false"), std::string::npos) << e.what();
  }
  integrator.precision = Precision::mixed;
  EXPECT_THROW(Simulation mixed(s.store, s.box, PairModel{}, integrator, half_settings(), Path::parallel),
               std::invalid_argument);
  // Called directly, the dispatcher refuses too, rather than run a full-list kernel on it.
  ParticleStore store = s.store;
  NeighbourList list(symmetric.cutoff(), half_settings());
  list.build(store, s.box);
  const ParallelPairKernel kernel(symmetric);
  EXPECT_THROW(kernel(select_features(symmetric, {true, true, false}, false), s.box, list, store), std::logic_error);
}

TEST(HalfList, SceneKeyAndItsRefusal) {
  const scene::Scene on = scene::read_scene_text("[[body]]\n[neighbours]\nhalf = true\n", "test.toml");
  EXPECT_TRUE(on.neighbours.half);
  EXPECT_FALSE(scene::read_scene_text("[[body]]\n", "test.toml").neighbours.half);
  try {
    scene::read_scene_text("[[material]]\nheat_scaling = \"symmetric\"\n[[body]]\n[neighbours]\nhalf = true\n",
                           "test.toml");
    ADD_FAILURE() << "accepted";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.toml:5"), std::string::npos) << what;
    EXPECT_NE(what.find("neighbours.half"), std::string::npos) << what;
    EXPECT_NE(what.find("per-particle heat scaling"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace molten
