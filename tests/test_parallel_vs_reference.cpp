// The parallel path against the reference path: per-particle forces, heat
// rates, n_i and the energy of one evaluation, then whole trajectories.
// Registered at 1, 2, 3 and 4 OpenMP threads (tests/CMakeLists.txt).
//
// Tolerances: one evaluation agrees to 1e-12 (scaled error, scale 1 in the
// model's units: the paths sum the same terms in different orders and the
// reference uses the general m-n exponents); 100-step trajectories to 1e-9.

#include <gtest/gtest.h>

#include <functional>
#include <unordered_map>

#include "core/simulation.hpp"
#include "kernels/dispatch.hpp"
#include "kernels/parallel/kernel_table.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "systems.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::System;

struct Variant {
  const char* name;
  PairModel model;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  v.push_back({"seed", PairModel{}});
  PairModel dim;
  dim.heat_scaling = HeatScaling::dimension;
  v.push_back({"dimension", dim});
  PairModel sym;
  sym.heat_scaling = HeatScaling::symmetric;
  v.push_back({"symmetric", sym});
  PairModel sharp;
  sharp.material.weight = WeightKind::none;
  sharp.material.r_c = 1.5;
  v.push_back({"sharp cutoff", sharp});
  PairModel general;
  general.material.m = 3;
  general.material.n = 6;
  general.material.conductivity = 2.5;
  v.push_back({"m = 3, n = 6", general});
  PairModel damped;
  damped.pair_damping = 0.7;
  v.push_back({"pair damping", damped});
  return v;
}

// Where the reference's pairs come from: its brute-force search, or the list
// the parallel kernel runs on (for sizes the O(N^2) search is too slow for;
// the list is checked against the search in test_neighbours.cpp).
enum class ReferencePairs { brute_force, the_list };

// `move` runs on both stores after the list build, as the drift does between builds.
void compare_one_evaluation(const System& system, const Variant& variant,
                            const std::function<void(ParticleStore&)>& move = {},
                            ReferencePairs pairs = ReferencePairs::brute_force) {
  SCOPED_TRACE(variant.name);
  ParticleStore par = system.store, ref = system.store;
  NeighbourList list(variant.model.cutoff(), {0.2, 0});
  list.build(par, system.box);
  if (move) {
    move(par);
    move(ref);
    ASSERT_FALSE(list.needs_rebuild(par));
  }
  const ParallelPairKernel kernel(variant.model);
  const KernelResult rp = kernel(select_features(variant.model, {true, true, true}, false), system.box, list, par);
  reference::NeighbourSets sets;
  if (pairs == ReferencePairs::the_list) {
    sets.resize(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) sets[i].assign(list.row(i), list.row(i) + list.count(i));
  }
  const KernelResult rr = pairs == ReferencePairs::the_list ? reference::pair_kernel(variant.model, system.box, ref, sets)
                                                            : reference::pair_kernel(variant.model, system.box, ref);

  // The list build wrapped positions into the box; match particles by id.
  ASSERT_EQ(par.size(), ref.size());
  double largest_force = 0.0, largest_heat = 0.0;
  for (std::size_t i = 0; i < par.size(); ++i) {
    ASSERT_EQ(par.id[i], ref.id[i]);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR_SCALED(par.force(i)[a], ref.force(i)[a], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(par.heat_rate[i], ref.heat_rate[i], 1e-12, 1.0);
    EXPECT_EQ(par.n_neighbours[i], ref.n_neighbours[i]);
    largest_force = std::max(largest_force, ref.force(i).norm());
    largest_heat = std::max(largest_heat, std::abs(ref.heat_rate[i]));
  }
  EXPECT_NEAR_SCALED(rp.potential_energy, rr.potential_energy, 1e-12, 1.0);
  // The comparison is not vacuous: the system is far from equilibrium and hot spots conduct.
  EXPECT_GT(largest_force, 0.1);
  EXPECT_GT(largest_heat, 0.01);
  EXPECT_LT(rr.potential_energy, 0.0);
}

TEST(ParallelVsReference, PeriodicBlockOneEvaluation) {
  const System s = testing::fcc_system(9, true, 1.5, 0.08);  // 2916 particles
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ParallelVsReference, BlockLargeEnoughForTheRecordsPrefetch) {
  // From parallel::kPrefetchFrom particles on, the hand-vectorised rows
  // prefetch the records of a row kPrefetchAhead rows on, reading that row's
  // indices: 64^3 cells of 4 are 2^20 particles, the first size that does.
  const System s = testing::fcc_system(64, true, 1.5, 0.08);
  ASSERT_GE(s.store.size(), parallel::kPrefetchFrom);
  compare_one_evaluation(s, variants()[0], {}, ReferencePairs::the_list);
}

TEST(ParallelVsReference, ParticlesAcrossTheFacesBetweenBuilds) {
  // Positions are wrapped only at a build: particles that drift out through a
  // periodic face keep their raw coordinates until the next one, and the rows
  // NeighbourList::wraps() marks must still take the minimum image. Every
  // particle within 0.3 of a face moves 0.09 (under skin/2) outwards.
  const System s = testing::fcc_system(9, true, 1.5, 0.08);
  const auto outwards = [&s](ParticleStore& store) {
    double* c[3] = {store.x.data(), store.y.data(), store.z.data()};
    std::size_t crossed = 0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        const double lo = s.box.lo()[a], hi = s.box.hi()[a];
        const double x = s.box.wrap(c[a][i], a);
        if (x - lo < 0.3) {
          c[a][i] -= 0.09;
          crossed += x - lo < 0.09 ? 1 : 0;
          break;
        }
        if (hi - x < 0.3) {
          c[a][i] += 0.09;
          crossed += hi - x < 0.09 ? 1 : 0;
          break;
        }
      }
    }
    EXPECT_GT(crossed, 50u) << "some particles should leave the box";
  };
  for (const Variant& v : variants()) compare_one_evaluation(s, v, outwards);
}

TEST(ParallelVsReference, OpenBlockOneEvaluation) {
  const System s = testing::fcc_system(9, false, 1.5, 0.08);
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ParallelVsReference, ForcesSumToZeroInPeriodicBox) {
  // Newton's third law pair by pair, damping included: no net force on the system.
  const System s = testing::fcc_system(8, true, 1.5, 0.08);
  for (const Variant& v : variants()) {
    SCOPED_TRACE(v.name);
    ParticleStore store = s.store;
    NeighbourList list(v.model.cutoff(), {0.2, 0});
    list.build(store, s.box);
    ParallelPairKernel(v.model)(select_features(v.model, {true, false, false}, false), s.box, list, store);
    Vec3 total = Vec3::Zero();
    double largest = 0.0;
    for (std::size_t i = 0; i < store.size(); ++i) {
      total += store.force(i);
      largest = std::max(largest, store.force(i).norm());
    }
    EXPECT_LT(total.norm(), 1e-12 * largest * static_cast<double>(store.size()));
    EXPECT_GT(largest, 0.1);
  }
}

TEST(ParallelVsReference, PastTheValidityLimit) {
  // psi up to 16 > h e_o = 12: the clamp and gas branches of eq. 6.13's inversion.
  const System s = testing::fcc_system(8, true, 8.0, 0.08);
  for (Validity v : {Validity::clamp, Validity::gas}) {
    PairModel model;
    model.material.validity = v;
    compare_one_evaluation(s, {to_string(v), model});
  }
}

// A 6-cell periodic block whose store has a specific-heat column, sigma_i = sigma_of(i).
System with_specific_heat(const std::function<double(std::size_t)>& sigma_of) {
  System s = testing::fcc_system(6, true, 1.5, 0.08);
  ParticleStore store(OptionalColumns{true, false});
  store.resize(s.store.size());
  for (std::size_t i = 0; i < store.size(); ++i) {
    store.x[i] = s.store.x[i], store.y[i] = s.store.y[i], store.z[i] = s.store.z[i];
    store.psi[i] = s.store.psi[i];
    store.specific_heat[i] = sigma_of(i);
  }
  s.store = store;
  return s;
}

TEST(ParallelVsReference, PerParticleSpecificHeat) {
  compare_one_evaluation(with_specific_heat([](std::size_t i) { return 0.5 + static_cast<double>(i % 5); }),
                         variants()[0]);
}

// Every particle's heat capacity sigma_i m_i the same runs the kernels that
// take the records' psi for theta; the tests above all do. Different ones run
// the kernels that gather theta (features.hpp, Capacity).
TEST(ParallelVsReference, PerParticleMasses) {
  System s = testing::fcc_system(9, true, 1.5, 0.08);
  for (std::size_t i = 0; i < s.store.size(); ++i) s.store.mass[i] = 1.0 + 0.25 * static_cast<double>(i % 4);
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ParallelVsReference, OneCapacityOtherThanOne) {
  // The kernels that take psi get heat_factor / C from the dispatcher; with
  // C = 1, as in the tests above, a missing or doubled 1/C would not show.
  System s = testing::fcc_system(9, true, 1.5, 0.08);
  for (double& m : s.store.mass) m = 1.5;
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ParallelVsReference, EveryFeatureSetOfOneCapacityHasAKernel) {
  // The dispatcher calls the Capacity::uniform kernel of every canonical
  // feature set that keeps the field, in double and in mixed precision.
  int kept = 0;
  for (std::uint32_t i = 0; i < kFeatureCombinations; ++i) {
    for (Precision p : {Precision::fp64, Precision::mixed}) {
      KernelFeatures f = features_from_index(i);
      f.precision = p;
      f.capacity = Capacity::uniform;
      if (!instantiable(f)) continue;
      ++kept;
      EXPECT_NE(parallel::find_kernel(f), nullptr) << "index " << i;
      KernelFeatures gathered = f;
      gathered.capacity = Capacity::per_particle;
      EXPECT_NE(parallel::find_kernel(f), parallel::find_kernel(gathered)) << "index " << i;
    }
  }
  EXPECT_GT(kept, 50);
}

TEST(ParallelVsReference, OneParticleOfAnotherMass) {
  // Its neighbours' heat rates hold its theta = psi / (sigma 1.5): a kernel
  // that took the others' capacity for it would be off by half its theta.
  System s = testing::fcc_system(9, true, 1.5, 0.08);
  s.store.mass[s.store.size() / 2] = 1.5;
  for (const Variant& v : variants()) compare_one_evaluation(s, v);
}

TEST(ParallelVsReference, OneSpecificHeatInTheColumn) {
  // A column whose values are all the same is one capacity.
  compare_one_evaluation(with_specific_heat([](std::size_t) { return 0.5; }), variants()[0]);
}

// Positions (minimum image), velocities and psi of two runs, matched by id.
void compare_trajectories(Simulation& par, Simulation& ref, double tolerance) {
  const ParticleStore& p = par.store();
  const ParticleStore& r = ref.store();
  std::unordered_map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < r.size(); ++i) index[r.id[i]] = i;
  double dx = 0.0, dv = 0.0, dpsi = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = index.at(p.id[i]);
    dx = std::max(dx, par.box().minimum_image(p.position(i) - r.position(k)).cwiseAbs().maxCoeff());
    dv = std::max(dv, (p.velocity(i) - r.velocity(k)).cwiseAbs().maxCoeff());
    dpsi = std::max(dpsi, std::abs(p.psi[i] - r.psi[k]));
    moved = std::max(moved, r.velocity(k).norm());
  }
  EXPECT_LT(dx, tolerance);
  EXPECT_LT(dv, tolerance);
  EXPECT_LT(dpsi, tolerance);
  EXPECT_GT(moved, 0.05) << "the particles should have moved";
}

void trajectory_case(bool periodic, PairModel model, Scheme scheme, int heat_substeps) {
  const System s = testing::fcc_system(7, periodic, 1.5, 0.05, 9, 0.2);  // 1372 particles
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  integrator.scheme = scheme;
  integrator.heat_substeps = heat_substeps;
  Simulation par(s.store, s.box, model, integrator, {0.2, 5}, Path::parallel);
  Simulation ref(s.store, s.box, model, integrator, {0.2, 5}, Path::reference);
  par.run(100);
  ref.run(100);
  EXPECT_GT(par.neighbours().builds(), 1) << "the list should have been rebuilt and reordered";
  compare_trajectories(par, ref, 1e-9);
  const Energies ep = par.energies(), er = ref.energies();
  EXPECT_NEAR_SCALED(ep.potential, er.potential, 1e-9, 1.0);
  EXPECT_NEAR_SCALED(ep.thermal, er.thermal, 1e-9, 1.0);
}

TEST(ParallelVsReference, PeriodicTrajectory) {
  trajectory_case(true, PairModel{}, Scheme::velocity_verlet, 1);
}

TEST(ParallelVsReference, OpenTrajectorySymmetricHeatSymplecticEuler) {
  PairModel model;
  model.heat_scaling = HeatScaling::symmetric;
  model.material.conductivity = 3.0;
  trajectory_case(false, model, Scheme::symplectic_euler, 3);
}

}  // namespace
}  // namespace molten
