#pragma once
// The parallel pair kernel on a half list (NeighbourSettings::half): each pair
// once, in the row of its lower index, its force and heat flow written to both
// particles (Newton's third law; eqs. 6.7 and 6.13 are symmetric in i and j).
// The rows are pair_kernel_vec.hpp's, four pairs per simd::Vec block, with the
// j-side terms added into the thread's own partial sums.
//
// Opt-in, because the sums then depend on the thread count: thread t owns a
// fixed range of rows (static schedule) and its own ThreadSums slice, and the
// slices are added in thread order, so a run is bitwise repeatable at one
// thread count but not across thread counts. The full-list kernels are the
// default for that reason (docs/performance.md, "Half lists").

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "kernels/parallel/pair_kernel_vec.hpp"
#include "kernels/parallel/thread_sums.hpp"
#include "kernels/simd/vec.hpp"

namespace molten::parallel {

template <KernelFeatures F>
KernelResult pair_kernel_half(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s,
                              ThreadSums& sums) {
  static_assert(half_list_covers(F));
  constexpr int N = kVecLanes;
  using Vec = simd::Vec<N>;
  using Mask = simd::Mask<N>;

  pack_pair_records(s);
  const std::size_t n = s.size();
  sums.reshape(n, omp_get_max_threads());
  const int threads = sums.threads();
  const BlockInputs in(c, box, s);
  const Vec zero = 0.0;

  const std::size_t blocks = (n + kEnergyBlock - 1) / kEnergyBlock;
  std::vector<double> block_energy(F.energy ? blocks : 0, 0.0);

#pragma omp parallel num_threads(threads)
  {
    double* out = sums.records(omp_get_thread_num());
    double* out_members = sums.members(omp_get_thread_num());
    // Static, so that which thread adds which pair does not change from call to call.
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      double energy_b = 0.0;
      const std::size_t end = std::min(n, (b + 1) * kEnergyBlock);
      for (std::size_t i = b * kEnergyBlock; i < end; ++i) {
        const RowParticle p = row_particle<F>(in, i);
        RowSums sum;
        for_each_block(list.row(i), list.count(i), [&](const std::uint32_t* j, Mask live) __attribute__((always_inline)) {
          const BlockTerms t = block_terms<F>(in, p, j, live);
          sum.add(t);
          // j receives -F_ij and the opposite flow (eqs. 6.7, 6.13 are symmetric in i, j).
          simd::add_transposed(out, j, -t.fx, -t.fy, -t.fz, -t.heat);
          for (int l = 0; l < N; ++l) out_members[j[l]] += t.member.v[l];
        });
        out[4 * i] += simd::horizontal_sum(sum.fx);
        out[4 * i + 1] += simd::horizontal_sum(sum.fy);
        out[4 * i + 2] += simd::horizontal_sum(sum.fz);
        out[4 * i + 3] += simd::horizontal_sum(sum.heat);
        out_members[i] += simd::horizontal_sum(sum.members);
        if constexpr (F.energy) energy_b += simd::horizontal_sum(sum.energy);
      }
      if constexpr (F.energy) block_energy[b] = energy_b;
    }

    // The slices in thread order, each zeroed behind the read for the next call.
    double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
    double* heat_rate = s.heat_rate.data();
    double* n_nb = s.n_neighbours.data();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      Vec total = zero;
      double members_i = 0.0;
      for (int t = 0; t < threads; ++t) {
        double* r = sums.records(t) + 4 * i;
        total += simd::load(r);
        simd::store(r, zero);
        members_i += sums.members(t)[i];
        sums.members(t)[i] = 0.0;
      }
      if constexpr (F.force) {
        fx[i] = total.v[0];
        fy[i] = total.v[1];
        fz[i] = total.v[2];
      }
      if constexpr (F.heat) heat_rate[i] = members_i > 0.0 ? c.heat_factor * total.v[3] / members_i : 0.0;
      n_nb[i] = members_i;
    }
  }

  KernelResult result;
  for (double e : block_energy) result.potential_energy += e;
  return result;
}

}  // namespace molten::parallel
