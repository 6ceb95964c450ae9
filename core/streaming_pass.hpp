#pragma once
// Whether a streaming pass over n particles runs on the OpenMP team: the
// per-step passes of a few flops per particle (the kicks and drift, the heat
// update, the checks), which carry
// `if(parallel : streams_in_parallel(n))` (a plain `if` on `parallel for
// simd` would switch off the simd construct too; the loops without simd
// carry a plain `if(streams_in_parallel(n))`).
//
// Why: an OpenMP region's fork and join cost more than such a pass over a
// few thousand particles takes on one thread. On the 2-core benchmark VM a
// pass like the drift over six columns took 4.4 us on one thread and 6.2 us
// on two at 3,000 particles; the two broke even near 10,000, and two threads
// took 0.59 times one at 30,000 (docs/performance.md). Below the threshold
// the pass runs on the calling thread with the same result: these passes are
// elementwise, or reduce by max, min, or, or a sum that only detects a NaN.
// The kernels and the list build keep their own schedules; the packing of
// the kernel's records runs inside the kernel's own region
// (parallel::pack_pair_records).

#include <cstddef>

namespace molten {

inline constexpr std::size_t kStreamingParallelMin = 16384;

inline bool streams_in_parallel(std::size_t n) { return n >= kStreamingParallelMin; }

}  // namespace molten
