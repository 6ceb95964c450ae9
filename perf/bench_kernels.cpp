// The pair kernels on the standard workload's Verlet list:
//   kernel_parallel/force_heat  molten::ParallelPairKernel, force + heat, energy off (the step's kernel)
//   kernel_parallel/force       the same with heat off: the cost of heat is the difference
//   kernel_parallel/force_heat_damped  the step's kernel with pair damping 0.1 (beam_melt's): the
//                               rows that read the neighbours' velocities and theta as a second record
//   kernel_parallel/force_heat_mixed  the step's kernel in mixed precision (float pair
//                               arithmetic, double sums); max_rel_*_diff against the double kernel
//   kernel_reference/force_heat reference::pair_kernel on the same listed pairs (NeighbourSets
//                               converted from the list); it always computes force, heat, n_i and E_P
// ns_per_pair counts every listed pair (r < cutoff + skin); ns_per_useful_pair only those
// inside the cutoff (the sum of the n_neighbours column after a call).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "kernels/dispatch.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

double sum_n_neighbours(const ParticleStore& s) {
  double total = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) total += s.n_neighbours[i];
  return total;
}

void pair_counters(benchmark::State& state, const Workload& w, double useful) {
  const double n = w.particles();
  const double listed = w.listed_pairs();
  state.counters["N"] = n;
  state.counters["pairs_per_particle"] = listed / n;
  state.counters["useful_per_particle"] = useful / n;
  state.counters["ns_per_pair"] = ns_per(listed);
  state.counters["ns_per_useful_pair"] = ns_per(useful);
  state.counters["particles_per_s"] = per_second(n);
  std::size_t wrapping = 0;
  for (std::size_t i = 0; i < w.size(); ++i) wrapping += w.list.wraps(i) ? 1 : 0;
  state.counters["rows_wrapping"] = static_cast<double>(wrapping) / n;  // rows that take the minimum image
}

void kernel_parallel(benchmark::State& state, int cells, int threads, bool heat, Precision precision,
                     double damping) {
  const ScopedThreads guard(threads);
  Workload& w = standard_workload(cells);
  PairModel model = w.model;
  model.pair_damping = damping;
  const ParallelPairKernel kernel(model);
  const KernelFeatures features = select_features(model, {true, heat, false, precision}, false);
  // The damped rows take twice the pair records: on a copy, so that the cached
  // store, which the list benchmarks copy, keeps the standard workload's bytes.
  std::optional<ParticleStore> copy;
  if (damping > 0.0) copy = w.store;
  ParticleStore& store = copy ? *copy : w.store;
  for (auto _ : state) {
    const KernelResult r = kernel(features, w.box, w.list, store);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  pair_counters(state, w, sum_n_neighbours(store));
  if (precision == Precision::mixed) {
    const ParticleStore mixed = store;
    kernel(select_features(model, {true, heat, false}, false), w.box, w.list, store);
    double df = 0.0, fmax = 0.0, dh = 0.0, hmax = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      df = std::max(df, (mixed.force(i) - store.force(i)).cwiseAbs().maxCoeff());
      fmax = std::max(fmax, store.force(i).cwiseAbs().maxCoeff());
      dh = std::max(dh, std::abs(mixed.heat_rate[i] - store.heat_rate[i]));
      hmax = std::max(hmax, std::abs(store.heat_rate[i]));
    }
    state.counters["max_rel_force_diff"] = fmax > 0.0 ? df / fmax : df;
    state.counters["max_rel_heat_diff"] = hmax > 0.0 ? dh / hmax : dh;
  }
}

// Largest |parallel - reference| of the force components and of the heat rate,
// each relative to the largest magnitude, measured once per size.
struct Agreement {
  double force = 0.0;
  double heat = 0.0;
};

Agreement agreement(Workload& w, const reference::NeighbourSets& sets) {
  static std::map<int, Agreement> cache;
  if (auto it = cache.find(w.cells); it != cache.end()) return it->second;
  const ParallelPairKernel kernel(w.model);
  kernel(select_features(w.model, {true, true, false}, false), w.box, w.list, w.store);
  const ParticleStore parallel = w.store;
  reference::pair_kernel(w.model, w.box, w.store, sets);
  double df = 0.0, fmax = 0.0, dh = 0.0, hmax = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Vec3 fp = parallel.force(i), fr = w.store.force(i);
    df = std::max(df, (fp - fr).cwiseAbs().maxCoeff());
    fmax = std::max(fmax, fr.cwiseAbs().maxCoeff());
    dh = std::max(dh, std::abs(parallel.heat_rate[i] - w.store.heat_rate[i]));
    hmax = std::max(hmax, std::abs(w.store.heat_rate[i]));
  }
  const Agreement a{fmax > 0.0 ? df / fmax : df, hmax > 0.0 ? dh / hmax : dh};
  cache.emplace(w.cells, a);
  return a;
}

void kernel_reference(benchmark::State& state, int cells) {
  const ScopedThreads guard(1);  // serial; the guard pins it with the one-thread runs
  Workload& w = standard_workload(cells);
  const reference::NeighbourSets& sets = reference_sets(cells);
  const Agreement a = agreement(w, sets);
  for (auto _ : state) {
    const KernelResult r = reference::pair_kernel(w.model, w.box, w.store, sets);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  pair_counters(state, w, sum_n_neighbours(w.store));
  state.counters["max_rel_force_diff"] = a.force;
  state.counters["max_rel_heat_diff"] = a.heat;
}

}  // namespace

void register_kernel_benchmarks(const Options& options) {
  for (const int cells : options.sizes) {
    for (const bool heat : {true, false}) {
      for (const int threads : options.threads) {
        // The force-only variant shows the cost of heat; the default thread count suffices.
        if (!heat && threads != options.max_threads) continue;
        const std::string name = std::string(heat ? "kernel_parallel/force_heat/" : "kernel_parallel/force/") +
                                 size_tag(cells) + "/" + thread_tag(threads);
        configure(
            benchmark::RegisterBenchmark(name.c_str(), kernel_parallel, cells, threads, heat, Precision::fp64, 0.0),
            options, 0.5);
      }
    }
    const std::string damped =
        "kernel_parallel/force_heat_damped/" + size_tag(cells) + "/" + thread_tag(options.max_threads);
    configure(benchmark::RegisterBenchmark(damped.c_str(), kernel_parallel, cells, options.max_threads, true,
                                           Precision::fp64, 0.1),
              options, 0.5);
    for (const int threads : options.threads) {
      const std::string name = "kernel_parallel/force_heat_mixed/" + size_tag(cells) + "/" + thread_tag(threads);
      configure(
          benchmark::RegisterBenchmark(name.c_str(), kernel_parallel, cells, threads, true, Precision::mixed, 0.0),
          options, 0.5);
    }
    // Serial, one allocation per particle: the 2M call takes seconds, still affordable.
    const std::string name = "kernel_reference/force_heat/" + size_tag(cells) + "/serial";
    configure(benchmark::RegisterBenchmark(name.c_str(), kernel_reference, cells), options, 1.0);
  }
}

}  // namespace molten::perf
