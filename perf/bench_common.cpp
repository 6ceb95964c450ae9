// The thread-count and CPU guard of bench_common.hpp.

#include "perf/bench_common.hpp"

#include <cstdio>
#include <cstdlib>

namespace molten::perf {
namespace {

int pinned_cpu = -1;

}  // namespace

void pin_single_thread_runs(int cpu) { pinned_cpu = cpu; }

ScopedThreads::ScopedThreads(int threads) : saved_threads_(omp_get_max_threads()) {
  omp_set_num_threads(threads);
  if (threads != 1 || pinned_cpu < 0) return;
  if (sched_getaffinity(0, sizeof(saved_mask_), &saved_mask_) != 0) {
    std::perror("molten_bench: sched_getaffinity");
    std::exit(2);
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(pinned_cpu, &one);
  // main() checked that the CPU is in the process's mask, so this fails only
  // if something outside changed the mask since: a timing on another CPU
  // than the one reported would be wrong without a sign, so stop.
  if (sched_setaffinity(0, sizeof(one), &one) != 0) {
    std::perror("molten_bench: sched_setaffinity (--molten_pin_1thread)");
    std::exit(2);
  }
  pinned_ = true;
}

ScopedThreads::~ScopedThreads() {
  if (pinned_ && sched_setaffinity(0, sizeof(saved_mask_), &saved_mask_) != 0) {
    std::perror("molten_bench: sched_setaffinity (restoring the CPU mask)");
    std::exit(2);
  }
  omp_set_num_threads(saved_threads_);
}

}  // namespace molten::perf
