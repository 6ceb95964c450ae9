// The stability estimate (core/stability.hpp) on the standard workload's list:
//   stability/N:.../omp:T  molten::estimate_stability, as Simulation::step() runs it
//                          once per run (the heat substep check) and stability() on demand
// It sums over the same listed pairs as the kernel, so ns_per_pair compares the two.

#include <benchmark/benchmark.h>

#include "core/stability.hpp"
#include "kernels/dispatch.hpp"
#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

void stability(benchmark::State& state, int cells, int threads) {
  const ScopedThreads guard(threads);
  Workload& w = standard_workload(cells);
  // The estimate reads n_i, which the kernel writes.
  const ParallelPairKernel kernel(w.model);
  kernel(select_features(w.model, {true, true, false}, false), w.box, w.list, w.store);
  for (auto _ : state) {
    const StabilityEstimate e = estimate_stability(w.store, w.box, w.model, w.list);
    benchmark::DoNotOptimize(e);
  }
  state.counters["N"] = w.particles();
  state.counters["ns_per_pair"] = ns_per(w.listed_pairs());
}

}  // namespace

void register_stability_benchmarks(const Options& options) {
  for (const int cells : options.sizes) {
    for (const int threads : options.threads) {
      const std::string name = "stability/" + size_tag(cells) + "/" + thread_tag(threads);
      configure(benchmark::RegisterBenchmark(name.c_str(), stability, cells, threads), options, 0.5);
    }
  }
}

}  // namespace molten::perf
