// The cluster-pair study (perf/cluster_pairs.hpp) against the reference path,
// so that the figures docs/performance.md quotes for it come from a kernel
// that computes the model. Registered at 1 and 2 OpenMP threads.
//
// Tolerance: 1e-12 scaled (tests/tolerance.hpp), as parallel against
// reference: the same terms summed in another order.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "kernels/dispatch.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "perf/cluster_pairs.hpp"
#include "perf/workload.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

// The standard workload at 4,000 particles (10 FCC cells per side): large
// enough that some clusters lie farther than the list radius from every face,
// so the kernel runs both its rows, with and without the minimum image.
perf::Workload small_workload(int cells = 10) {
  perf::Workload w = perf::make_workload(cells);
  update_temperatures(w.model, w.store);
  return w;
}

double list_radius(const perf::Workload& w) { return w.model.cutoff() + w.neighbours.skin; }

void run_cluster_kernel(perf::Workload& w, perf::ClusterPairList& l) {
  perf::pack_clusters(l, w.store);
  perf::cluster_pair_kernel(pair::Constants::from(w.model), w.box, l);
  perf::unpack_clusters(l, w.store);
}

TEST(ClusterStudy, EveryParticleHasOneSlotAndEveryClusterListsItself) {
  perf::Workload w = small_workload();
  const perf::ClusterPairList l = perf::build_cluster_pairs(w.store, w.box, list_radius(w));
  std::vector<int> seen(w.size(), 0);
  for (const std::uint32_t p : l.particle_of_slot) {
    if (p != perf::ClusterPairList::kFiller) ++seen.at(p);
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(w.size()));
  for (std::size_t c = 0; c < l.clusters; ++c) {
    const auto first = l.j_clusters.begin() + l.offsets[c], last = l.j_clusters.begin() + l.offsets[c + 1];
    EXPECT_TRUE(std::is_sorted(first, last)) << "cluster " << c;
    EXPECT_TRUE(std::binary_search(first, last, static_cast<std::uint32_t>(c))) << "cluster " << c;
  }
}

TEST(ClusterStudy, MatchesTheReferenceKernel) {
  perf::Workload w = small_workload();
  ASSERT_EQ(select_features(w.model, {true, true, false}, false), perf::kClusterFeatures);
  ParticleStore expected = w.store;
  reference::pair_kernel(w.model, w.box, expected);
  perf::ClusterPairList l = perf::build_cluster_pairs(w.store, w.box, list_radius(w));
  const auto wrapping = std::count(l.wraps.begin(), l.wraps.end(), 1);
  EXPECT_GT(wrapping, 0);
  EXPECT_LT(wrapping, static_cast<long>(l.clusters));
  run_cluster_kernel(w, l);
  double useful = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w.store.n_neighbours[i], expected.n_neighbours[i]) << "particle " << i;
    EXPECT_NEAR_SCALED(w.store.fx[i], expected.fx[i], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(w.store.fy[i], expected.fy[i], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(w.store.fz[i], expected.fz[i], 1e-12, 1.0);
    EXPECT_NEAR_SCALED(w.store.heat_rate[i], expected.heat_rate[i], 1e-12, 1.0);
    useful += w.store.n_neighbours[i];
  }
  // The jittered FCC block: 12 + 6 + 24 neighbours inside r_b = sqrt(3), about 30 on average.
  EXPECT_GT(useful / w.particles(), 25.0);
  EXPECT_LT(useful / l.pair_slots(), 0.5);
}

TEST(ClusterStudy, SameBitsOnOneThreadAndOnMany) {
  perf::Workload w = small_workload();
  perf::ClusterPairList l = perf::build_cluster_pairs(w.store, w.box, list_radius(w));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  run_cluster_kernel(w, l);
  const ParticleStore one = w.store;
  omp_set_num_threads(std::max(threads, 2));
  run_cluster_kernel(w, l);
  omp_set_num_threads(threads);
  for (std::size_t i = 0; i < w.size(); ++i) {
    ASSERT_EQ(w.store.fx[i], one.fx[i]) << "particle " << i;
    ASSERT_EQ(w.store.fy[i], one.fy[i]) << "particle " << i;
    ASSERT_EQ(w.store.fz[i], one.fz[i]) << "particle " << i;
    ASSERT_EQ(w.store.heat_rate[i], one.heat_rate[i]) << "particle " << i;
  }
}

TEST(ClusterStudy, RefusesWhatItIsNotBuiltFor) {
  perf::Workload w = small_workload();
  const Box open(w.box.lo(), w.box.hi(), {true, true, false});
  EXPECT_THROW(perf::build_cluster_pairs(w.store, open, list_radius(w)), std::invalid_argument);
  // 4 cells: 4 columns per axis, where the list radius reaches 2 on either side.
  perf::Workload narrow = small_workload(4);
  EXPECT_THROW(perf::build_cluster_pairs(narrow.store, narrow.box, list_radius(narrow)), std::invalid_argument);
  w.store.x[7] = w.box.hi()[0] + 0.1;
  EXPECT_THROW(perf::build_cluster_pairs(w.store, w.box, list_radius(w)), std::invalid_argument);
}

}  // namespace
}  // namespace molten
