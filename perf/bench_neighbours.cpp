// Neighbour-list build (NeighbourList::build) on the sorted standard workload,
// timed apart from the kernels:
//   neighbour_build          cell grid + CSR lists, no reordering (reorder_every = 0)
//   neighbour_build_reorder  the same plus the spatial sort every build (reorder_every = 1);
//                            a Simulation sorts every 10th build (NeighbourSettings default)
//   neighbour_build_fresh    the build of a new NeighbourList, whose arrays are all allocated
//                            and first touched in the build: a run's first build, or one after
//                            the list outgrew its storage (the new list is made untimed)

#include <benchmark/benchmark.h>

#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

enum class Build { reuse, reorder, fresh };

void neighbour_build(benchmark::State& state, int cells, int threads, Build kind) {
  const ScopedThreads guard(threads);
  const Workload& w = standard_workload(cells);
  ParticleStore store = w.store;  // build() wraps and may reorder: keep the cached store intact
  const NeighbourSettings settings{w.neighbours.skin, kind == Build::reorder ? 1 : 0};
  NeighbourList list(w.model.cutoff(), settings);
  for (auto _ : state) {
    if (kind == Build::fresh) {
      state.PauseTiming();
      list = NeighbourList(w.model.cutoff(), settings);
      state.ResumeTiming();
    }
    list.build(store, w.box);
    benchmark::DoNotOptimize(list.pair_entries());
    benchmark::ClobberMemory();
  }
  const double n = w.particles();
  state.counters["N"] = n;
  state.counters["particles_per_s"] = per_second(n);
  state.counters["entries_per_particle"] = static_cast<double>(list.pair_entries()) / n;
  state.counters["bytes_per_particle"] = static_cast<double>(store.bytes() + list.bytes()) / n;
  state.counters["store_bytes_per_particle"] = static_cast<double>(store.bytes()) / n;
  state.counters["list_bytes_per_particle"] = static_cast<double>(list.bytes()) / n;
}

}  // namespace

void register_neighbour_benchmarks(const Options& options) {
  for (const Build kind : {Build::reuse, Build::reorder, Build::fresh}) {
    for (const int cells : options.sizes) {
      for (const int threads : options.threads) {
        // The 1-thread variant of the sorting build adds little: only the default count.
        if (kind == Build::reorder && threads != options.max_threads) continue;
        const char* what = kind == Build::reuse     ? "neighbour_build/"
                           : kind == Build::reorder ? "neighbour_build_reorder/"
                                                    : "neighbour_build_fresh/";
        const std::string name = what + size_tag(cells) + "/" + thread_tag(threads);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), neighbour_build, cells, threads, kind);
        configure(b, options, 0.5);
      }
    }
  }
}

}  // namespace molten::perf
