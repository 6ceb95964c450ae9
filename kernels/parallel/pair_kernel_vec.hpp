#pragma once
// The parallel pair kernel for the plain physics in double precision, with
// each row vectorised by hand: kVecLanes pairs per simd::Vec block. Included only
// by pair_kernel_impl.hpp, whose pair_kernel<F> calls it for those feature
// sets (hand_vectorised()); the extended physics and mixed precision keep the
// omp simd loop there. Its block of pairs (block_terms) is also the half-list
// kernel's (pair_kernel_half.hpp).
//
// Why: in the omp simd loop GCC 12 gathers x, y, z, psi and theta by scalar
// loads and inserts, about half of that loop's time (docs/performance.md).
// Here x, y, z and psi of a block's neighbours come in as 32-byte records and
// one transpose, and a row's last, partial block is masked, so no pair runs
// scalar. The physics is the same pair_formulas.hpp, at R = simd::Vec.
//
// Results stay independent of the thread count: each row's sums run in a
// fixed order (lane sums, then horizontal_sum()), written by the one
// thread that owns the row, and energies are summed per kEnergyBlock.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "kernels/parallel/pair_kernel.hpp"
#include "kernels/simd/vec.hpp"

namespace molten::parallel {

// The feature sets pair_kernel_vec serves: one material (no per-pair table),
// one scalar k, the full heat sum, in double.
constexpr bool hand_vectorised(KernelFeatures f) { return !f.extended() && f.precision == Precision::fp64; }

// Pairs per block: four doubles, one 256-bit register. Eight (AVX-512, one
// 512-bit register) was measured no faster on the benchmark machine
// (docs/performance.md).
inline constexpr int kVecLanes = 4;

// Writes s.pair_records: x, y, z and psi of particle i at [4i, 4i + 4).
inline void pack_pair_records(ParticleStore& s) {
  const std::size_t n = s.size();
  s.pair_records.resize(4 * n);
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data(), *psi = s.psi.data();
  double* rec = s.pair_records.data();
#pragma omp parallel for simd schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    rec[4 * i] = x[i];
    rec[4 * i + 1] = y[i];
    rec[4 * i + 2] = z[i];
    rec[4 * i + 3] = psi[i];
  }
}

// What a row's kernel reads for every block: the columns, the box and the
// constants at R = Vec.
struct BlockInputs {
  using Vec = simd::Vec<kVecLanes>;
  const double* rec;
  const double* theta;
  const double *vx, *vy, *vz;
  const double* n_nb;
  Vec Lx, Ly, Lz, iLx, iLy, iLz;
  pair::ConstantsIn<Vec> cv;

  BlockInputs(const pair::Constants& c, const Box& box, const ParticleStore& s)
      : rec(s.pair_records.data()),
        theta(s.theta.data()),
        vx(s.vx.data()),
        vy(s.vy.data()),
        vz(s.vz.data()),
        n_nb(s.n_neighbours.data()),
        Lx(box.image_length(0)),
        Ly(box.image_length(1)),
        Lz(box.image_length(2)),
        iLx(box.inverse_image_length(0)),
        iLy(box.inverse_image_length(1)),
        iLz(box.inverse_image_length(2)),
        cv(c.as<Vec>()) {}
};

// Particle i of a row, broadcast to every lane.
struct RowParticle {
  using Vec = simd::Vec<kVecLanes>;
  Vec x, y, z, psi, theta, vx, vy, vz, n;
};

template <KernelFeatures F>
[[gnu::always_inline]] inline RowParticle row_particle(const BlockInputs& in, std::size_t i) {
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;
  return {in.rec[4 * i],
          in.rec[4 * i + 1],
          in.rec[4 * i + 2],
          in.rec[4 * i + 3],
          F.heat ? in.theta[i] : 0.0,
          F.damping ? in.vx[i] : 0.0,
          F.damping ? in.vy[i] : 0.0,
          F.damping ? in.vz[i] : 0.0,
          symmetric ? in.n_nb[i] : 0.0};
}

// What the pairs (i, j[l]) of one block give i: force, heat flow (eq. 6.7
// before the 1/n norm), membership and the whole pair energy U_ij, zero in the
// lanes outside `live` or beyond the cutoff.
struct BlockTerms {
  using Vec = simd::Vec<kVecLanes>;
  Vec fx, fy, fz, heat, member, energy;
};

// A row's sums over its blocks, lane by lane (horizontal_sum() at the row's end).
struct RowSums {
  using Vec = simd::Vec<kVecLanes>;
  Vec fx = 0.0, fy = 0.0, fz = 0.0, heat = 0.0, members = 0.0, energy = 0.0;

  [[gnu::always_inline]] void add(const BlockTerms& t) {
    fx += t.fx;
    fy += t.fy;
    fz += t.fz;
    heat += t.heat;
    members += t.member;
    energy += t.energy;
  }
};

// Forced inline: a call per block, or the block as a lambda called from a
// loop in a helper, cost the rows 1.3-1.5 times their time under GCC 12
// (docs/performance.md).
template <KernelFeatures F>
[[gnu::always_inline]] inline BlockTerms block_terms(const BlockInputs& in, const RowParticle& p,
                                                     const std::uint32_t* j, simd::Mask<kVecLanes> live) {
  constexpr int N = kVecLanes;
  using Vec = simd::Vec<N>;
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;
  const pair::GeometryIn<Vec>& g = in.cv.geometry;
  const Vec zero = 0.0;
  Vec xj, yj, zj, psi_j;
  simd::load_transposed(in.rec, j, xj, yj, zj, psi_j);
  Vec dx = xj - p.x, dy = yj - p.y, dz = zj - p.z;
  dx -= in.Lx * simd::round_nearest(dx * in.iLx);
  dy -= in.Ly * simd::round_nearest(dy * in.iLy);
  dz -= in.Lz * simd::round_nearest(dz * in.iLz);
  const Vec r2 = dx * dx + dy * dy + dz * dz;
  const simd::Mask<N> inside = (r2 < g.cutoff2) & live;
  BlockTerms t{zero, zero, zero, zero, simd::select(inside, Vec(1.0), zero), zero};
  if constexpr (F.force) {
    const Vec e = F.thermoelastic ? pair::depth(p.psi, psi_j, in.cv.two_h_e_o, in.cv.inv_2h) : in.cv.e_o;
    const pair::PairTermsIn<Vec> u = pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, e, g, in.cv);
    Vec f_over_r = u.force_over_r;
    if constexpr (F.damping) {
      const Vec dv_dot_d = (simd::gather<N>(in.vx, j) - p.vx) * dx + (simd::gather<N>(in.vy, j) - p.vy) * dy +
                           (simd::gather<N>(in.vz, j) - p.vz) * dz;
      f_over_r += pair::damping_over_r2<F.weight>(r2, dv_dot_d, g, in.cv);
    }
    const Vec fr = simd::select(inside, f_over_r, zero);
    t.fx = fr * dx;
    t.fy = fr * dy;
    t.fz = fr * dz;
    if constexpr (F.energy) t.energy = simd::select(inside, u.energy, zero);
  }
  if constexpr (F.heat) {
    Vec g_ij = pair::heat_term(p.theta, simd::gather<N>(in.theta, j), r2);
    if constexpr (symmetric) g_ij *= pair::symmetric_scale(p.n, simd::gather<N>(in.n_nb, j));
    t.heat = simd::select(inside, g_ij, zero);
  }
  return t;
}

// Calls block(j, live) for each block of a row: whole blocks of N, then the
// last, partial block, whose empty lanes repeat its first neighbour so that
// they compute finite values that the mask then drops.
template <class Block>
[[gnu::always_inline]] inline void for_each_block(const std::uint32_t* row, std::uint32_t count, Block&& block) {
  constexpr int N = kVecLanes;
  std::uint32_t k = 0;
  for (; k + N <= count; k += N) block(row + k, simd::first_lanes<N>(N));
  if (k < count) {
    std::uint32_t j[N];
    for (std::uint32_t l = 0; l < N; ++l) j[l] = row[k + l < count ? k + l : k];
    block(j, simd::first_lanes<N>(count - k));
  }
}

template <KernelFeatures F>
KernelResult pair_kernel_vec(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s) {
  static_assert(hand_vectorised(F));
  using Mask = simd::Mask<kVecLanes>;
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;

  pack_pair_records(s);
  const std::size_t n = s.size();
  const BlockInputs in(c, box, s);
  double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
  double* heat_rate = s.heat_rate.data();
  double* n_nb = s.n_neighbours.data();

  // The same blocks as the omp simd kernel, written out: wrapped in a lambda
  // the rows ran 1.3-1.5 times slower under GCC 12 (docs/performance.md).
  const std::size_t blocks = (n + kEnergyBlock - 1) / kEnergyBlock;
  std::vector<double> block_energy(F.energy ? blocks : 0, 0.0);

#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    double energy_b = 0.0;
    const std::size_t end = std::min(n, (b + 1) * kEnergyBlock);
    for (std::size_t i = b * kEnergyBlock; i < end; ++i) {
      const RowParticle p = row_particle<F>(in, i);
      RowSums sum;
      for_each_block(list.row(i), list.count(i), [&](const std::uint32_t* j, Mask live) __attribute__((always_inline)) {
        sum.add(block_terms<F>(in, p, j, live));
      });

      const double members_i = simd::horizontal_sum(sum.members);
      if constexpr (F.force) {
        fx[i] = simd::horizontal_sum(sum.fx);
        fy[i] = simd::horizontal_sum(sum.fy);
        fz[i] = simd::horizontal_sum(sum.fz);
      }
      if constexpr (F.heat) {
        const double h = simd::horizontal_sum(sum.heat);
        if constexpr (symmetric) {
          heat_rate[i] = c.heat_factor * h;
        } else {
          heat_rate[i] = members_i > 0.0 ? c.heat_factor * h / members_i : 0.0;
        }
      }
      if constexpr (!symmetric) n_nb[i] = members_i;
      // Each pair is in both rows: half its energy to each.
      if constexpr (F.energy) energy_b += 0.5 * simd::horizontal_sum(sum.energy);
    }
    if constexpr (F.energy) block_energy[b] = energy_b;
  }

  KernelResult result;
  for (double e : block_energy) result.potential_energy += e;
  return result;
}

}  // namespace molten::parallel
