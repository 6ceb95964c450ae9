#pragma once
// The parallel fused pair kernel: OpenMP over particles, one SIMD sweep over
// each particle's full neighbour list yields force, heat rate, n_i and (only
// when asked) potential energy. Mirrors kernels/reference/pair_kernel.hpp,
// which computes the same quantities plainly.
//
// Optimisations against the reference (each keeps results thread-count independent):
//   - full lists, so each particle's sums are written by one thread, no atomics;
//   - branch-free inner loop (masks for r < cutoff, clamped weight): for the
//     plain physics, rows vectorised by hand eight pairs at a time under
//     AVX-512, else four, from packed records (pair_kernel_vec.hpp; twice as
//     many at a time in mixed precision);
//     for the extended physics under omp simd;
//   - features fixed at compile time: no heat, energy or psi loads unless used;
//   - the m = 2, n = 4 shape needs only r^2;
//   - temperatures precomputed in the theta column (one gather instead of
//     three), or, with one heat capacity for all, none (Capacity::uniform);
//   - energy summed per fixed block of particles, then blocks in order, so the
//     total is the same for any thread count.

#include <algorithm>
#include <bit>
#include <cstddef>

#include "core/box.hpp"
#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"
#include "kernels/features.hpp"
#include "kernels/kernel_result.hpp"
#include "kernels/pair_formulas.hpp"

namespace molten::parallel {

// Writes fx, fy, fz (if F.force), heat_rate (if F.heat) and n_neighbours (unless
// F.norm is symmetric, which reads n_neighbours from count_neighbours()).
// Reads x, y, z, psi (if thermoelastic, mixed or a uniform capacity), theta
// (if heat, unless the capacity is uniform: features.hpp), v (if
// damping), material (if mixed, indexing `mixing`) and conductivity (if per-particle k).
// With F.capacity uniform, c.heat_factor must hold 1/C (ParallelPairKernel passes it so).
template <KernelFeatures F>
KernelResult pair_kernel(const pair::Constants& c, const pair::MixingTable& mixing, const Box& box,
                         const NeighbourList& list, ParticleStore& s);

// n_i = |N_i| for every particle: the pass the symmetric heat norm needs first.
void count_neighbours(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s);

// From this many particles on (the records alone 32 MiB, beyond the last-level
// cache) the hand-vectorised rows prefetch the records of the row
// kPrefetchAhead rows on. At 2M and 8M the kernel on two threads ran 1.04
// and 1.05 times faster; at 32k and 256k, where the records stay in cache,
// prefetches (one every four entries) made it 1.5-2 % slower
// (docs/performance.md, "Prefetching the records").
inline constexpr std::size_t kPrefetchFrom = std::size_t{1} << 20;
inline constexpr std::size_t kPrefetchAhead = 4;

// Rows per block, the unit the kernels' threads take (OwnedBlocks) and of
// their energy sum: a function of n alone, so that the summation tree does not
// depend on the thread count. 256 rows, or fewer where n holds fewer than 16
// blocks of 256, to keep 9 to 16 blocks (at least 64 rows each), so that a
// small scene still has blocks enough to balance: three blocks ran a
// 2,916-particle kernel on 2 threads at 1.45 times 1 thread. 256 rather than
// 1024 since the threads own their rows: the last stolen block, on which the
// other thread may wait, is a quarter as long (alone, the 32,000-particle
// kernel on two threads 1.0 % faster, 4 of 4 A/B pairs; under the earlier
// dynamic schedule, which moved every block between the cores, 256 had made
// that step 4 % slower; docs/performance.md).
inline std::size_t energy_block(std::size_t n) {
  return std::clamp<std::size_t>(std::bit_ceil((n + 15) / 16), 64, 256);
}

// SIMD lanes of the pair loop (omp simd simdlen). Left to itself GCC 12 takes
// 16, as many 32-bit indices as fill a 512-bit register: a row of ~42 pairs
// then runs 32 in vectors and up to 15 in the scalar remainder loop. Eight
// (one AVX-512 or two AVX2 registers of doubles) leaves at most 7 there and made
// the kernel about 1.4 times faster (docs/performance.md).
inline constexpr std::uint32_t kLanes = 8;

}  // namespace molten::parallel
