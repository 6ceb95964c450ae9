// The cluster-pair study (perf/cluster_pairs.hpp) on the standard workload,
// to be read beside kernel_parallel/force_heat of the same run:
//   cluster_study/build/N:.../serial  clustering and the cluster-pair list (one thread)
//   cluster_study/kernel/N:.../omp:T  pack_clusters, cluster_pair_kernel, unpack_clusters:
//                                     what replaces one call of the production kernel
//   cluster_study/kernel_only/...     cluster_pair_kernel alone, on columns packed once
// ns_per_useful_pair counts the pairs inside the cutoff (the same count as
// kernel_parallel's); pair_slots_per_particle the pairs the kernel computes;
// clusters_wrapping the share of rows that take the minimum image;
// max_rel_*_diff compares its results with the production kernel's.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kernels/dispatch.hpp"
#include "perf/bench_common.hpp"
#include "perf/cluster_pairs.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

double list_radius(const Workload& w) { return w.model.cutoff() + w.neighbours.skin; }

void cluster_build(benchmark::State& state, int cells) {
  Workload& w = standard_workload(cells);
  for (auto _ : state) {
    ClusterPairList l = build_cluster_pairs(w.store, w.box, list_radius(w));
    benchmark::DoNotOptimize(l.j_clusters.data());
  }
  state.counters["N"] = w.particles();
}

void cluster_kernel(benchmark::State& state, int cells, int threads, bool pack) {
  const ScopedThreads guard(threads);
  Workload& w = standard_workload(cells);
  const ParallelPairKernel kernel(w.model);
  const KernelFeatures features = select_features(w.model, {true, true, false}, false);
  if (features != kClusterFeatures) throw std::logic_error("cluster study: the workload's features changed");
  // The production kernel's results, and theta, which it fills.
  kernel(features, w.box, w.list, w.store);
  const ParticleStore expected = w.store;
  ClusterPairList l = build_cluster_pairs(w.store, w.box, list_radius(w));
  pack_clusters(l, w.store);
  for (auto _ : state) {
    if (pack) pack_clusters(l, w.store);
    cluster_pair_kernel(kernel.constants(), w.box, l);
    if (pack) unpack_clusters(l, w.store);
    benchmark::ClobberMemory();
  }
  unpack_clusters(l, w.store);
  double df = 0.0, fmax = 0.0, dh = 0.0, hmax = 0.0, dn = 0.0, useful = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    df = std::max(df, (expected.force(i) - w.store.force(i)).cwiseAbs().maxCoeff());
    fmax = std::max(fmax, expected.force(i).cwiseAbs().maxCoeff());
    dh = std::max(dh, std::abs(expected.heat_rate[i] - w.store.heat_rate[i]));
    hmax = std::max(hmax, std::abs(expected.heat_rate[i]));
    dn = std::max(dn, std::abs(expected.n_neighbours[i] - w.store.n_neighbours[i]));
    useful += w.store.n_neighbours[i];
  }
  const double n = w.particles();
  state.counters["N"] = n;
  state.counters["ns_per_useful_pair"] = ns_per(useful);
  state.counters["particles_per_s"] = per_second(n);
  state.counters["pair_slots_per_particle"] = l.pair_slots() / n;
  state.counters["useful_fraction"] = useful / l.pair_slots();
  state.counters["particle_cluster_slots_per_particle"] = particle_cluster_slots(l, w.box, list_radius(w)) / n;
  state.counters["list_bytes_per_particle"] = static_cast<double>(l.list_bytes()) / n;
  state.counters["fillers"] = static_cast<double>(l.slots()) - n;
  // Clusters whose rows take the minimum image (within the list radius of a face).
  state.counters["clusters_wrapping"] =
      static_cast<double>(std::count(l.wraps.begin(), l.wraps.end(), 1)) / static_cast<double>(l.clusters);
  state.counters["max_rel_force_diff"] = fmax > 0.0 ? df / fmax : df;
  state.counters["max_rel_heat_diff"] = hmax > 0.0 ? dh / hmax : dh;
  state.counters["max_n_diff"] = dn;
}

}  // namespace

void register_cluster_benchmarks(const Options& options) {
  for (const int cells : options.sizes) {
    const std::string build = "cluster_study/build/" + size_tag(cells) + "/serial";
    configure(benchmark::RegisterBenchmark(build.c_str(), cluster_build, cells), options, 0.5);
    for (const int threads : options.threads) {
      for (const bool pack : {true, false}) {
        const std::string name =
            std::string("cluster_study/") + (pack ? "kernel/" : "kernel_only/") + size_tag(cells) + "/" + thread_tag(threads);
        configure(benchmark::RegisterBenchmark(name.c_str(), cluster_kernel, cells, threads, pack), options, 0.5);
      }
    }
  }
}

}  // namespace molten::perf
