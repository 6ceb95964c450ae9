#pragma once
// Definition of parallel::pair_kernel<F>; included only by the files that
// instantiate it (the generated kernel_table_*.cpp). The plain physics, in
// double or mixed precision, runs pair_kernel_vec.hpp's hand-vectorised rows;
// the extended physics (double only) runs the omp simd loop below.

#include <omp.h>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "core/block_claims.hpp"
#include "kernels/parallel/kernel_table.hpp"
#include "kernels/parallel/pair_kernel.hpp"
#include "kernels/parallel/pair_kernel_vec.hpp"

namespace molten::parallel {

// One omp simd sweep per row; GCC vectorises it (8 lanes) with emulated gathers.
template <KernelFeatures F>
KernelResult pair_kernel_omp_simd(const pair::Constants& c, const pair::MixingTable& mixing, const Box& box,
                                  const NeighbourList& list, ParticleStore& s) {
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;
  constexpr bool mixed = F.pairing == Pairing::mixed;
  constexpr bool smooth = F.heat && F.heat_weight == HeatWeight::smooth;
  constexpr bool per_particle_k = F.heat && F.conduction == Conduction::per_particle;
  constexpr bool tensor_k = F.heat && F.conduction == Conduction::tensor;
  // Membership and the smooth heat weight need the pair's lengths; mixed pairs
  // read them (and the depth) from the table, scaled by expansion at their psi.
  constexpr bool reads_psi = F.thermoelastic || mixed;
  static_assert(F.precision == Precision::fp64, "mixed precision runs the hand-vectorised rows");

  const std::size_t n = s.size();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data();
  const double* psi = s.psi.data();
  const double* theta = s.theta.data();
  const double* k_col = s.conductivity.data();
  const std::int32_t* material = s.material.data();
  const pair::MixedCoefficients* table = mixing.pairs.data();
  const std::size_t materials = mixing.materials;
  const double *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data();
  double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
  double* heat_rate = s.heat_rate.data();
  double* n_nb = s.n_neighbours.data();
  const double Lx = box.image_length(0), Ly = box.image_length(1), Lz = box.image_length(2);
  const double iLx = box.inverse_image_length(0), iLy = box.inverse_image_length(1),
               iLz = box.inverse_image_length(2);
  const double heat_factor = F.conduction == Conduction::uniform ? c.heat_factor : c.geometric_factor;
  const pair::PairCoefficients uniform_pc{c.two_h_e_o, c.inv_2h, c.geometry};

  const std::size_t rows_per_block = energy_block(n);
  const std::size_t blocks = (n + rows_per_block - 1) / rows_per_block;
  std::vector<double> block_energy(F.energy ? blocks : 0, 0.0);

  // Each thread runs its own rows first (OwnedBlocks, core/block_claims.hpp).
  OwnedBlocks claims(n, rows_per_block, omp_get_max_threads());
#pragma omp parallel
  for (std::size_t b; (b = claims.take(omp_get_thread_num())) < blocks;) {
    double energy_b = 0.0;
    const std::size_t end = std::min(n, (b + 1) * rows_per_block);
    for (std::size_t i = b * rows_per_block; i < end; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i];
      const double psi_i = reads_psi ? psi[i] : 0.0;
      const double theta_i = F.heat ? theta[i] : 0.0;
      const double k_i = per_particle_k ? k_col[i] : 0.0;
      const pair::MixedCoefficients* table_i = mixed ? table + static_cast<std::size_t>(material[i]) * materials : nullptr;
      const double vxi = F.damping ? vx[i] : 0.0, vyi = F.damping ? vy[i] : 0.0, vzi = F.damping ? vz[i] : 0.0;
      const double n_i = symmetric ? n_nb[i] : 0.0;
      const std::uint32_t* row = list.row(i);
      const std::uint32_t count = list.count(i);
      double fxi = 0.0, fyi = 0.0, fzi = 0.0, heat = 0.0, members = 0.0, energy_i = 0.0;
      // Per pair: gathers x, y, z (+ psi, theta, v); ~45 flops with heat and the cubic weight.
#pragma omp simd simdlen(kLanes) reduction(+ : fxi, fyi, fzi, heat, members, energy_i)
      for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint32_t j = row[k];
        double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
        dx -= Lx * std::nearbyint(dx * iLx);
        dy -= Ly * std::nearbyint(dy * iLy);
        dz -= Lz * std::nearbyint(dz * iLz);
        const double r2 = dx * dx + dy * dy + dz * dz;
        // A mixed pair's own coefficients; any other pair refers to the model's.
        // (A per-pair copy of the model's, even loop-invariant, made GCC 12's
        // vectorised loop 2.7 times slower.)
        pair::PairCoefficients mixed_pc{};
        if constexpr (mixed) mixed_pc = pair::coefficients_at(table_i[material[j]], psi_i, psi[j]);
        const pair::PairCoefficients& pc = mixed ? mixed_pc : uniform_pc;
        const bool inside = r2 < pc.geometry.cutoff2;
        const pair::Geometry& g = pc.geometry;
        double weight = 1;  // of the heat term and of n_i
        if constexpr (smooth) weight = pair::cubic_weight(std::sqrt(r2), g).w;
        members += inside ? weight : 0.0;
        if constexpr (F.force) {
          const double e = reads_psi ? pair::depth(psi_i, psi[j], pc.two_h_e_o, pc.inv_2h) : c.e_o;
          const pair::PairTerms t = pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, e, g, c);
          double f_over_r = t.force_over_r;
          if constexpr (F.damping) {
            const double dv_dot_d = (vx[j] - vxi) * dx + (vy[j] - vyi) * dy + (vz[j] - vzi) * dz;
            f_over_r += pair::damping_over_r2<F.weight>(r2, dv_dot_d, g, c);
          }
          const double fr = inside ? f_over_r : 0.0;
          fxi += fr * dx;
          fyi += fr * dy;
          fzi += fr * dz;
          if constexpr (F.energy) energy_i += inside ? 0.5 * t.energy : 0.0;
        }
        if constexpr (F.heat) {
          double g_ij = weight * pair::heat_term(theta_i, theta[j], r2);
          if constexpr (symmetric) g_ij *= pair::symmetric_scale(n_i, n_nb[j]);
          if constexpr (per_particle_k) g_ij *= pair::harmonic_mean(k_i, k_col[j]);
          if constexpr (tensor_k) g_ij *= c.tensor.along(dx, dy, dz) / r2;
          heat += inside ? g_ij : 0.0;
        }
      }
      if constexpr (F.force) {
        fx[i] = fxi;
        fy[i] = fyi;
        fz[i] = fzi;
      }
      if constexpr (F.heat) {
        if constexpr (symmetric) {
          heat_rate[i] = heat_factor * heat;
        } else {
          heat_rate[i] = members > 0.0 ? heat_factor * heat / members : 0.0;
        }
      }
      if constexpr (!symmetric) n_nb[i] = members;
      energy_b += energy_i;
    }
    if constexpr (F.energy) block_energy[b] = energy_b;
  }

  KernelResult result;
  for (double e : block_energy) result.potential_energy += e;
  return result;
}

template <KernelFeatures F>
KernelResult pair_kernel(const pair::Constants& c, const pair::MixingTable& mixing, const Box& box,
                         const NeighbourList& list, ParticleStore& s) {
  static_assert(instantiable(F), "pair_kernel is instantiated for canonical feature sets only");
  if constexpr (hand_vectorised(F)) {
    return pair_kernel_vec<F>(c, box, list, s);
  } else {
    return pair_kernel_omp_simd<F>(c, mixing, box, list, s);
  }
}

}  // namespace molten::parallel

namespace molten::parallel {

template <bool Force, bool Heat, bool Damping, Validity V, KernelFeatures X, std::uint32_t I>
constexpr KernelFn table_entry() {
  constexpr KernelFeatures f = features_from_index(I, X);
  if constexpr (f.force == Force && f.heat == Heat && f.damping == Damping && f.validity == V && instantiable(f)) {
    return &pair_kernel<f>;
  } else {
    return nullptr;
  }
}

// The slice of the dispatch table whose kernels have these force, heat,
// damping and validity values and the extended fields of X.
template <bool Force, bool Heat, bool Damping, Validity V, KernelFeatures X, std::uint32_t... I>
constexpr std::array<KernelFn, sizeof...(I)> table_slice(std::integer_sequence<std::uint32_t, I...>) {
  return {table_entry<Force, Heat, Damping, V, X, I>()...};
}

template <bool Force, bool Heat, bool Damping, Validity V, KernelFeatures X>
KernelFn find_in_table(KernelFeatures f) {
  static constexpr auto table =
      table_slice<Force, Heat, Damping, V, X>(std::make_integer_sequence<std::uint32_t, kFeatureCombinations>{});
  return table[feature_index(f)];
}

constexpr KernelFeatures extended_fields(Pairing p, Conduction c, HeatWeight w) {
  KernelFeatures x;
  x.pairing = p;
  x.conduction = c;
  x.heat_weight = w;
  return x;
}

template <bool Force, bool Heat, bool Damping, Validity V, Pairing P, Conduction C>
KernelFn by_heat_weight(KernelFeatures f) {
  if (f.heat_weight == HeatWeight::smooth) {
    return find_in_table<Force, Heat, Damping, V, extended_fields(P, C, HeatWeight::smooth)>(f);
  }
  return find_in_table<Force, Heat, Damping, V, extended_fields(P, C, HeatWeight::full)>(f);
}

template <bool Force, bool Heat, bool Damping, Validity V, Pairing P>
KernelFn by_conduction(KernelFeatures f) {
  switch (f.conduction) {
    case Conduction::uniform: return by_heat_weight<Force, Heat, Damping, V, P, Conduction::uniform>(f);
    case Conduction::per_particle: return by_heat_weight<Force, Heat, Damping, V, P, Conduction::per_particle>(f);
    case Conduction::tensor: return by_heat_weight<Force, Heat, Damping, V, P, Conduction::tensor>(f);
  }
  return nullptr;
}

constexpr KernelFeatures precision_fields(Precision p, Capacity capacity = Capacity::per_particle) {
  KernelFeatures x;
  x.precision = p;
  x.capacity = capacity;
  return x;
}

template <bool Force, bool Heat, bool Damping, Validity V>
KernelFn find_in_slice(KernelFeatures f) {
  // Tables of a uniform capacity exist only in the slices canonical() keeps it in.
  if (f.capacity == Capacity::uniform) {
    if constexpr (Heat && !Damping) {
      if (f.extended()) return nullptr;
      return f.precision == Precision::mixed
                 ? find_in_table<Force, Heat, Damping, V, precision_fields(Precision::mixed, Capacity::uniform)>(f)
                 : find_in_table<Force, Heat, Damping, V, precision_fields(Precision::fp64, Capacity::uniform)>(f);
    }
    return nullptr;
  }
  if (f.precision == Precision::mixed) {
    return f.extended() ? nullptr : find_in_table<Force, Heat, Damping, V, precision_fields(Precision::mixed)>(f);
  }
  if (f.pairing == Pairing::mixed) return by_conduction<Force, Heat, Damping, V, Pairing::mixed>(f);
  return by_conduction<Force, Heat, Damping, V, Pairing::uniform>(f);
}

}  // namespace molten::parallel
