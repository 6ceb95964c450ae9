#pragma once
// The parallel pair kernel for the plain physics, with each row vectorised by
// hand: kVecLanes pairs per simd::Vec block (in mixed precision, two blocks
// whose pair arithmetic runs as 2 kVecLanes floats). Included only by
// pair_kernel_impl.hpp, whose pair_kernel<F> calls it for those feature sets
// (hand_vectorised(), features.hpp); the extended physics keeps the omp simd loop there.
//
// Why: in the omp simd loop GCC 12 gathers x, y, z, psi and theta by scalar
// loads and inserts, about half of that loop's time (docs/performance.md).
// Here x, y, z and psi of a block's neighbours come in as 32-byte records and
// one transpose, and a row's last, partial block is masked, so no pair runs
// scalar. The physics is the same pair_formulas.hpp, at R = simd::Vec.
//
// Results stay independent of the thread count: each row's sums run in a
// fixed order (lane sums, then horizontal_sum()), written by the one
// thread that owns the row, and energies are summed per energy_block().

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/block_claims.hpp"
#include "kernels/parallel/pair_kernel.hpp"
#include "kernels/simd/vec.hpp"

namespace molten::parallel {

// Pairs per block: eight doubles, one 512-bit register, where the build has
// AVX-512 (the benchmark machine's divider and square root take a 512-bit
// vector in the time of a 256-bit one, docs/performance.md); four, one 256-bit
// register, elsewhere. Mixed precision runs two blocks at once, their pair
// arithmetic in 2 N floats, one register of the same width.
#ifdef __AVX512F__
inline constexpr int kVecLanes = 8;
#else
inline constexpr int kVecLanes = 4;
#endif

// Writes x, y, z and psi of particle i to its record and, for the damped
// rows, vx, vy, vz and theta to its second record (pair_record_doubles()
// in particle_store.hpp has the layout). Called by every
// thread of the kernel's team: each packs its schedule(static) share, the
// rows OwnedBlocks gives it first, and the barrier at the loop's end lets the
// rows read any record. Inside the kernel's region rather than a region of
// its own: one fork and join fewer per evaluation. Out of line: inlined into
// the region, it changed GCC 12's code for the rows, and the force + heat
// rows ran 1 % slower (docs/performance.md, "Fewer regions and passes in the
// step"). The damped records come after the others, in the same buffer, so
// that the call is the same for every kernel: a third argument changed the
// register allocation of the undamped rows.
static_assert(kPairRecordWidth == 4, "simd::load_transposed reads records of four doubles");

template <bool Damping>
__attribute__((noinline)) void pack_pair_records(const ParticleStore& s, double* rec) {
  const std::size_t n = s.size();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *psi = s.psi.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data(), *theta = s.theta.data();
  double* damping_rec = rec + second_pair_records_at(n);
#pragma omp for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    rec[4 * i] = x[i];
    rec[4 * i + 1] = y[i];
    rec[4 * i + 2] = z[i];
    rec[4 * i + 3] = psi[i];
    if constexpr (Damping) {
      damping_rec[4 * i] = vx[i];
      damping_rec[4 * i + 1] = vy[i];
      damping_rec[4 * i + 2] = vz[i];
      damping_rec[4 * i + 3] = theta[i];
    }
  }
}

template <KernelFeatures F>
KernelResult pair_kernel_vec(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s) {
  static_assert(hand_vectorised(F));
  // Mixed precision: the pair's potential, weight and heat term in float, on
  // 2 N pairs at once; positions, differences, membership and sums in double.
  constexpr bool mixed_precision = F.precision == Precision::mixed;
  constexpr int N = kVecLanes;
  using Vec = simd::Vec<N>;
  using Mask = simd::Mask<N>;
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;
  // One heat capacity C for all (features.hpp): the heat term's "temperatures"
  // are the records' psi, and c.heat_factor comes with 1/C in it.
  constexpr bool uniform_capacity = F.heat && F.capacity == Capacity::uniform;
  // The damped rows read each neighbour's velocity and theta as a second
  // record (pack_pair_records), where they gathered four columns
  // (docs/performance.md, "The damped rows' second record").
  constexpr bool damped = reads_second_records(F);
  static_assert(!(damped && uniform_capacity), "the damped rows take theta from their records (canonical())");

  const std::size_t n = s.size();
  // Grown, never shrunk here: a damped scene's heat substeps run undamped
  // kernels, and shrinking would clear the second records (AlignedBuffer) each time.
  const std::size_t records = pair_record_doubles(n, damped);
  if (s.pair_records.size() < records) s.pair_records.resize(records);
  const double* rec = s.pair_records.data();
  const double* damping_rec = rec + second_pair_records_at(n);
  const double* theta = s.theta.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data();
  double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
  double* heat_rate = s.heat_rate.data();
  double* n_nb = s.n_neighbours.data();
  const Vec Lx = box.image_length(0), Ly = box.image_length(1), Lz = box.image_length(2);
  const Vec iLx = box.inverse_image_length(0), iLy = box.inverse_image_length(1),
             iLz = box.inverse_image_length(2);
  const pair::ConstantsIn<Vec> cv = c.as<Vec>();
  const pair::GeometryIn<Vec>& g = cv.geometry;
  static_assert(!mixed_precision || !F.energy, "energies are summed by the double kernels (canonical())");
  using VecF = simd::Vec<2 * N, float>;
  // The constants in float, which only the mixed rows read.
  const pair::ConstantsIn<VecF> cf = mixed_precision ? c.as<VecF>() : pair::ConstantsIn<VecF>{};
  const Vec zero = 0.0;

  // The same blocks as the omp simd kernel, written out. The lambdas in the
  // row are always_inline: the rows in a plain lambda ran 1.3-1.5 times
  // slower under GCC 12 (docs/performance.md).
  const std::size_t rows_per_block = energy_block(n);
  const std::size_t blocks = (n + rows_per_block - 1) / rows_per_block;
  std::vector<double> block_energy(F.energy ? blocks : 0, 0.0);
  const bool prefetch = n >= kPrefetchFrom;  // once per call, not per row (pair_kernel.hpp)

  // Each thread runs its own rows first (OwnedBlocks, core/block_claims.hpp).
  OwnedBlocks claims(n, rows_per_block, omp_get_max_threads());
#pragma omp parallel
  {
    pack_pair_records<damped>(s, s.pair_records.data());
    for (std::size_t b; (b = claims.take(omp_get_thread_num())) < blocks;) {
      double energy_b = 0.0;
      const std::size_t end = std::min(n, (b + 1) * rows_per_block);
      for (std::size_t i = b * rows_per_block; i < end; ++i) {
        const Vec xi = rec[4 * i], yi = rec[4 * i + 1], zi = rec[4 * i + 2], psi_i = rec[4 * i + 3];
        const Vec theta_i = uniform_capacity ? psi_i : Vec(F.heat ? theta[i] : 0.0);
        const Vec vxi = damped ? vx[i] : 0.0, vyi = damped ? vy[i] : 0.0, vzi = damped ? vz[i] : 0.0;
        const Vec n_i = symmetric ? n_nb[i] : 0.0;
        Vec fxi = zero, fyi = zero, fzi = zero, heat = zero, members = zero, energy_i = zero;

        // A block of N pairs (i, j[l]) in two stages, so that the rows can be
        // software-pipelined: the head (the records' loads, the distances, the
        // gathers) of the next block issues before the tail (the pair formulas
        // and the sums) of this one. Without `wrap` the row's minimum-image
        // shifts are all zero (NeighbourList::wraps).
        struct Head {
          Vec dx, dy, dz, r2, psi_j, theta_j, n_j, dv_dot_d;
        };
        auto head = [&](auto wrap, const std::uint32_t* j) __attribute__((always_inline)) {
          Head h{};  // the members F leaves unused stay zero, so copying a Head reads no indeterminate value
          Vec xj, yj, zj;
          simd::load_transposed(rec, j, xj, yj, zj, h.psi_j);
          h.dx = xj - xi, h.dy = yj - yi, h.dz = zj - zi;
          if constexpr (decltype(wrap)::value) {
            h.dx -= Lx * simd::round_nearest(h.dx * iLx);
            h.dy -= Ly * simd::round_nearest(h.dy * iLy);
            h.dz -= Lz * simd::round_nearest(h.dz * iLz);
          }
          h.r2 = h.dx * h.dx + h.dy * h.dy + h.dz * h.dz;
          if constexpr (damped) {
            Vec vxj, vyj, vzj;
            simd::load_transposed(damping_rec, j, vxj, vyj, vzj, h.theta_j);
            h.dv_dot_d = (vxj - vxi) * h.dx + (vyj - vyi) * h.dy + (vzj - vzi) * h.dz;
          } else if constexpr (F.heat && !uniform_capacity) {
            h.theta_j = simd::gather<N>(theta, j);
          }
          if constexpr (symmetric) h.n_j = simd::gather<N>(n_nb, j);
          return h;
        };
        // Lanes outside `live` add nothing.
        auto tail = [&](const Head& h, Mask live) __attribute__((always_inline)) {
          const Vec r2 = h.r2;
          const Mask inside = (r2 < g.cutoff2) & live;
          // Sums as select(inside, sum + term, sum): one masked add or FMA each
          // (AVX-512), where select(inside, term, 0) added a blend or a multiply.
          members = simd::select(inside, members + 1.0, members);
          if constexpr (F.force) {
            const Vec e = F.thermoelastic ? pair::depth(psi_i, h.psi_j, cv.two_h_e_o, cv.inv_2h) : cv.e_o;
            const pair::PairTermsIn<Vec> t =
                pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, e, g, cv);
            Vec f_over_r = t.force_over_r;
            if constexpr (F.damping) f_over_r += pair::damping_over_r2<F.weight>(r2, h.dv_dot_d, g, cv);
            fxi = simd::select(inside, fxi + f_over_r * h.dx, fxi);
            fyi = simd::select(inside, fyi + f_over_r * h.dy, fyi);
            fzi = simd::select(inside, fzi + f_over_r * h.dz, fzi);
            if constexpr (F.energy) energy_i = simd::select(inside, energy_i + 0.5 * t.energy, energy_i);
          }
          if constexpr (F.heat) {
            Vec g_ij = pair::heat_term(theta_i, uniform_capacity ? h.psi_j : h.theta_j, r2);
            if constexpr (symmetric) g_ij *= pair::symmetric_scale(n_i, h.n_j);
            heat = simd::select(inside, heat + g_ij, heat);
          }
        };

        // Two blocks of N pairs in mixed precision: the terms of 2N pairs in one
        // float vector, taken back to double for the sums, the first block's before the second's.
        auto tail_mixed = [&](const Head& ha, const Head& hb, Mask live_a, Mask live_b) __attribute__((always_inline)) {
          const Mask in_a = (ha.r2 < g.cutoff2) & live_a, in_b = (hb.r2 < g.cutoff2) & live_b;
          members = simd::select(in_a, members + 1.0, members);
          members = simd::select(in_b, members + 1.0, members);
          const VecF r2 = simd::narrow(ha.r2, hb.r2);
          if constexpr (F.force) {
            const VecF e = F.thermoelastic ? simd::narrow(pair::depth(psi_i, ha.psi_j, cv.two_h_e_o, cv.inv_2h),
                                                          pair::depth(psi_i, hb.psi_j, cv.two_h_e_o, cv.inv_2h))
                                           : cf.e_o;
            const pair::PairTermsIn<VecF> t =
                pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, e, cf.geometry, cf);
            VecF f_over_r = t.force_over_r;
            if constexpr (F.damping) {
              f_over_r += pair::damping_over_r2<F.weight>(r2, simd::narrow(ha.dv_dot_d, hb.dv_dot_d), cf.geometry, cf);
            }
            Vec fa, fb;
            simd::widen(f_over_r, fa, fb);
            fxi = simd::select(in_a, fxi + fa * ha.dx, fxi);
            fyi = simd::select(in_a, fyi + fa * ha.dy, fyi);
            fzi = simd::select(in_a, fzi + fa * ha.dz, fzi);
            fxi = simd::select(in_b, fxi + fb * hb.dx, fxi);
            fyi = simd::select(in_b, fyi + fb * hb.dy, fyi);
            fzi = simd::select(in_b, fzi + fb * hb.dz, fzi);
          }
          if constexpr (F.heat) {
            // The difference in double, as pair::heat_term takes it.
            const Vec& theta_a = uniform_capacity ? ha.psi_j : ha.theta_j;
            const Vec& theta_b = uniform_capacity ? hb.psi_j : hb.theta_j;
            const VecF g_ij = simd::narrow(theta_a - theta_i, theta_b - theta_i) / r2;
            Vec ga, gb;
            simd::widen(g_ij, ga, gb);
            if constexpr (symmetric) ga *= pair::symmetric_scale(n_i, ha.n_j), gb *= pair::symmetric_scale(n_i, hb.n_j);
            heat = simd::select(in_a, heat + ga, heat);
            heat = simd::select(in_b, heat + gb, heat);
          }
        };

        // A step of the row: one block of N pairs in double, two in mixed
        // precision, whose pair arithmetic shares one float vector.
        constexpr std::uint32_t B = mixed_precision ? 2 : 1, M = B * N;
        // Two named Heads, not an array of B: GCC 12 kept an array's Heads in
        // memory and the rows ran 1.6-1.9 times slower (docs/performance.md).
        struct HeadPair {
          Head a, b;
        };
        using Step = std::conditional_t<B == 1, Head, HeadPair>;
        auto step_head = [&](auto wrap, const std::uint32_t* j) __attribute__((always_inline)) {
          if constexpr (B == 1) {
            return head(wrap, j);
          } else {
            return HeadPair{head(wrap, j), head(wrap, j + N)};
          }
        };
        auto step_tail = [&](const Step& heads) __attribute__((always_inline)) {
          const Mask all = simd::first_lanes<N>(N);
          if constexpr (B == 1) {
            tail(heads, all);
          } else {
            tail_mixed(heads.a, heads.b, all, all);
          }
        };

        const std::uint32_t* row = list.row(i);
        const std::uint32_t count = list.count(i);
        // The records of row i + kPrefetchAhead, one per block of eight entries
        // (mostly one cell's, contiguous): at these sizes a cell's records come
        // from memory at their first touch, and the hardware prefetcher leaves
        // part of that wait exposed.
        if (prefetch && i + kPrefetchAhead < n) {
          const std::uint32_t* ahead = list.row(i + kPrefetchAhead);
          const std::uint32_t c_ahead = list.count(i + kPrefetchAhead);
          for (std::uint32_t k = 0; k < c_ahead; k += 8) {
            __builtin_prefetch(rec + kPairRecordWidth * ahead[k]);
            if constexpr (damped) __builtin_prefetch(damping_rec + kPairRecordWidth * ahead[k]);
          }
        }
        auto blocks_of_row = [&](auto wrap) __attribute__((always_inline)) {
          std::uint32_t k = 0;
          if (count >= M) {
            // The steps' sums are taken in row order, as without the pipeline.
            Step now = step_head(wrap, row);
            for (k = M; k + M <= count; k += M) {
              const Step next = step_head(wrap, row + k);
              step_tail(now);
              now = next;
            }
            step_tail(now);
          }
          if (k < count) {
            // The last step reads its blocks whole, up to N - 1 entries past
            // the row's end (NeighbourList::kRowOverread): its lanes there hold
            // other particles, whose terms the mask drops, whatever their
            // values (j may be i itself: r^2 = 0). In mixed precision, with at
            // most N pairs left, the second block is the first again, masked off.
            static_assert(N - 1 <= NeighbourList::kRowOverread);
            const std::uint32_t left = count - k;
            const Head first = head(wrap, row + k);
            if constexpr (B == 1) {
              tail(first, simd::first_lanes<N>(left));
            } else if (left <= N) {
              tail_mixed(first, first, simd::first_lanes<N>(left), simd::first_lanes<N>(0));
            } else {
              tail_mixed(first, head(wrap, row + k + N), simd::first_lanes<N>(N), simd::first_lanes<N>(left - N));
            }
          }
        };
        // Once per row, outside the pair loop: most rows are away from the faces.
        if (list.wraps(i)) {
          blocks_of_row(std::true_type{});
        } else {
          blocks_of_row(std::false_type{});
        }

        const double members_i = simd::horizontal_sum(members);
        if constexpr (F.force) {
          fx[i] = simd::horizontal_sum(fxi);
          fy[i] = simd::horizontal_sum(fyi);
          fz[i] = simd::horizontal_sum(fzi);
        }
        if constexpr (F.heat) {
          const double h = simd::horizontal_sum(heat);
          if constexpr (symmetric) {
            heat_rate[i] = c.heat_factor * h;
          } else {
            heat_rate[i] = members_i > 0.0 ? c.heat_factor * h / members_i : 0.0;
          }
        }
        if constexpr (!symmetric) n_nb[i] = members_i;
        energy_b += simd::horizontal_sum(energy_i);
      }
      if constexpr (F.energy) block_energy[b] = energy_b;
    }
  }

  KernelResult result;
  for (double e : block_energy) result.potential_energy += e;
  return result;
}

}  // namespace molten::parallel
