#pragma once
// Whether a streaming pass over n particles runs on the OpenMP team: the
// per-step passes of a few flops per particle (the kicks and drift, the heat
// update, the checks), which carry
// `if(parallel : streams_in_parallel(n))` (a plain `if` on `parallel for
// simd` would switch off the simd construct too; the loops without simd
// carry a plain `if(streams_in_parallel(n))`).
//
// Why: an OpenMP region's fork and join cost more than such a pass over a
// few thousand particles takes on one thread. But a pass on one thread also
// writes the other threads' rows, which the kernel then reads from another
// core's cache, and it reads the forces the kernel's other threads wrote. By
// the whole step on a 2-core benchmark VM, two threads with the passes on
// the team were 5 % slower than with them on one thread at 1,372 particles
// and 1.9 % at 2,048, 0.7 % faster at 2,916, 4 % at 4,000 and 10 % at
// 10,976 (the pass alone broke even near 10,000). On a second VM they were
// 0.9 % slower at 2,916 and 1.3 % faster at 4,000 (docs/performance.md,
// "Streaming passes on the team from 2,500 particles"). Below the threshold
// the pass runs on the calling thread with the same result: these passes are
// elementwise, or reduce by max, min, or, or a sum that only detects a NaN.
// The kernels and the list build keep their own schedules; the packing of
// the kernel's records runs inside the kernel's own region
// (parallel::pack_pair_records).

#include <cstddef>

namespace molten {

inline constexpr std::size_t kStreamingParallelMin = 2500;

inline bool streams_in_parallel(std::size_t n) { return n >= kStreamingParallelMin; }

}  // namespace molten
