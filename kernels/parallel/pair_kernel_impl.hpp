#pragma once
// Definition of parallel::pair_kernel<F>; included only by the files that
// instantiate it (pair_kernel.cpp).

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "kernels/parallel/kernel_table.hpp"
#include "kernels/parallel/pair_kernel.hpp"

namespace molten::parallel {

template <KernelFeatures F>
KernelResult pair_kernel(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s) {
  static_assert(instantiable(F), "pair_kernel is instantiated for canonical feature sets only");
  constexpr bool symmetric = F.heat && F.norm == HeatNorm::symmetric;

  const std::size_t n = s.size();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data();
  const double* psi = s.psi.data();
  const double* theta = s.theta.data();
  const double *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data();
  double *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
  double* heat_rate = s.heat_rate.data();
  double* n_nb = s.n_neighbours.data();
  const double Lx = box.image_length(0), Ly = box.image_length(1), Lz = box.image_length(2);
  const double iLx = box.inverse_image_length(0), iLy = box.inverse_image_length(1),
               iLz = box.inverse_image_length(2);

  const std::size_t blocks = (n + kEnergyBlock - 1) / kEnergyBlock;
  std::vector<double> block_energy(F.energy ? blocks : 0, 0.0);

#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < blocks; ++b) {
    double energy_b = 0.0;
    const std::size_t end = std::min(n, (b + 1) * kEnergyBlock);
    for (std::size_t i = b * kEnergyBlock; i < end; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i];
      const double psi_i = F.thermoelastic ? psi[i] : 0.0;
      const double theta_i = F.heat ? theta[i] : 0.0;
      const double vxi = F.damping ? vx[i] : 0.0, vyi = F.damping ? vy[i] : 0.0, vzi = F.damping ? vz[i] : 0.0;
      const double n_i = symmetric ? n_nb[i] : 0.0;
      const std::uint32_t* row = list.row(i);
      const std::uint32_t count = list.count(i);
      double fxi = 0.0, fyi = 0.0, fzi = 0.0, heat = 0.0, members = 0.0, energy_i = 0.0;
      // Per pair: gathers x, y, z (+ psi, theta, v); ~45 flops with heat and the cubic weight.
#pragma omp simd reduction(+ : fxi, fyi, fzi, heat, members, energy_i)
      for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint32_t j = row[k];
        double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
        dx -= Lx * std::nearbyint(dx * iLx);
        dy -= Ly * std::nearbyint(dy * iLy);
        dz -= Lz * std::nearbyint(dz * iLz);
        const double r2 = dx * dx + dy * dy + dz * dz;
        const bool inside = r2 < c.cutoff2;
        members += inside ? 1.0 : 0.0;
        if constexpr (F.force) {
          const double e = F.thermoelastic ? pair::depth(psi_i, psi[j], c) : c.e_o;
          const pair::PairTerms t = pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, e, c);
          double f_over_r = t.force_over_r;
          if constexpr (F.damping) {
            const double dv_dot_d = (vx[j] - vxi) * dx + (vy[j] - vyi) * dy + (vz[j] - vzi) * dz;
            f_over_r += pair::damping_over_r2<F.weight>(r2, dv_dot_d, c);
          }
          const double fr = inside ? f_over_r : 0.0;
          fxi += fr * dx;
          fyi += fr * dy;
          fzi += fr * dz;
          if constexpr (F.energy) energy_i += inside ? 0.5 * t.energy : 0.0;
        }
        if constexpr (F.heat) {
          double g = pair::heat_term(theta_i, theta[j], r2);
          if constexpr (symmetric) g *= pair::symmetric_scale(n_i, n_nb[j]);
          heat += inside ? g : 0.0;
        }
      }
      if constexpr (F.force) {
        fx[i] = fxi;
        fy[i] = fyi;
        fz[i] = fzi;
      }
      if constexpr (F.heat) {
        if constexpr (symmetric) {
          heat_rate[i] = c.heat_factor * heat;
        } else {
          heat_rate[i] = members > 0.0 ? c.heat_factor * heat / members : 0.0;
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

}  // namespace molten::parallel

namespace molten::parallel {

template <bool Force, bool Heat, bool Damping, Validity V, std::uint32_t I>
constexpr KernelFn table_entry() {
  constexpr KernelFeatures f = features_from_index(I);
  if constexpr (f.force == Force && f.heat == Heat && f.damping == Damping && f.validity == V && instantiable(f)) {
    return &pair_kernel<f>;
  } else {
    return nullptr;
  }
}

// The slice of the dispatch table whose kernels have these force, heat, damping and validity values.
template <bool Force, bool Heat, bool Damping, Validity V, std::uint32_t... I>
constexpr std::array<KernelFn, sizeof...(I)> table_slice(std::integer_sequence<std::uint32_t, I...>) {
  return {table_entry<Force, Heat, Damping, V, I>()...};
}

template <bool Force, bool Heat, bool Damping, Validity V>
KernelFn find_in_slice(KernelFeatures f) {
  static constexpr auto table =
      table_slice<Force, Heat, Damping, V>(std::make_integer_sequence<std::uint32_t, kFeatureCombinations>{});
  return table[feature_index(f)];
}

}  // namespace molten::parallel
