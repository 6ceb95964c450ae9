#pragma once
// What every benchmark file shares: the run options parsed by main.cpp, the
// OpenMP thread-count and CPU guard (bench_common.cpp), and the counter helpers.

#include <benchmark/benchmark.h>
#include <omp.h>
#include <sched.h>

#include <string>
#include <vector>

namespace molten::perf {

struct Options {
  std::vector<int> sizes;             // FCC cells per side; 4 n^3 particles each
  std::vector<int> threads;           // OpenMP thread counts for the parallel benchmarks
  int max_threads = 1;                // omp_get_max_threads() at start-up
  long steps = 200;                   // whole-step benchmark: steps timed per run (fixed, see bench_step.cpp)
  bool step_2m = false;               // also the whole step at 2M (about 3 minutes)
  bool step_force = false;            // also the whole step with heat off (step/verlet)
  std::vector<double> skins;          // --molten_skins: the skin study (step_skin), none by default
  long skin_warmup = 2000;            // steps run untimed before the skin study's window
  int pin_cpu = -1;                   // --molten_pin_1thread: the CPU of one-thread runs (-1: none)
  bool per_benchmark_min_time = true; // false when --benchmark_min_time is given (it must win)
  bool per_benchmark_repetitions = true;  // false when --benchmark_repetitions is given
};

// Registers each file's benchmarks (bench_neighbours.cpp, bench_kernels.cpp,
// bench_step.cpp, bench_stability.cpp, bench_cluster_pairs.cpp, bench_machine.cpp).
void register_neighbour_benchmarks(const Options& options);
void register_kernel_benchmarks(const Options& options);
void register_step_benchmarks(const Options& options);
void register_stability_benchmarks(const Options& options);
void register_cluster_benchmarks(const Options& options);
void register_machine_benchmarks(const Options& options);

// "N:32000/omp:2": the size and thread parts of every benchmark name; the
// summary script (perf/summarise_results.py) parses them.
std::string size_tag(int cells);
std::string thread_tag(int threads);
// "skin:0.2": the skin study's part (printed as %g; main.cpp refuses two skins that print alike).
std::string skin_tag(double skin);

// Real time (the OpenMP regions run on other threads), milliseconds, `min_time`
// seconds (none if 0) unless --benchmark_min_time overrides it, kRepetitions repetitions
// unless --benchmark_repetitions does (the console then shows only the aggregates).
void configure(benchmark::internal::Benchmark* b, const Options& options, double min_time);
inline constexpr int kRepetitions = 3;

// One-thread runs on one CPU (--molten_pin_1thread): the benchmark VM's two
// vCPUs differ by up to a quarter in cache and memory speed, so an unpinned
// one-thread run times whichever CPU it lands on (docs/performance.md, "The
// two vCPUs are not equal"). Set once by main() before any benchmark runs;
// -1, the default, pins nothing.
void pin_single_thread_runs(int cpu);

// Sets the OpenMP thread count for one benchmark run and restores it
// afterwards. For one thread it also pins the calling thread, which runs a
// one-thread OpenMP region itself, to that CPU when one is set,
// and restores the thread's CPU mask on the way out, before any later
// region starts workers (they inherit the mask of the thread that starts them).
// So a pinned benchmark must not start workers itself (a num_threads clause
// above 1): they would stay on the pinned CPU for every later run.
class ScopedThreads {
 public:
  explicit ScopedThreads(int threads);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_threads_;
  bool pinned_ = false;
  cpu_set_t saved_mask_{};
};

// Counters whose value is per iteration and which are reported per second of real time.
inline benchmark::Counter per_second(double per_iteration) {
  return benchmark::Counter(per_iteration, benchmark::Counter::kIsIterationInvariantRate);
}
// Nanoseconds per item, `items` being done once per iteration.
inline benchmark::Counter ns_per(double items) {
  return benchmark::Counter(items * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace molten::perf
