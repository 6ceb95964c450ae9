#include "stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kernels/features.hpp"
#include "kernels/pair_formulas.hpp"

namespace molten {

int StabilityEstimate::heat_substeps_for(double dt, double safety) const {
  if (!std::isfinite(dt_heat)) return 1;
  return std::max(1, static_cast<int>(std::ceil(dt / (safety * dt_heat))));
}

namespace {

// What one row's pairs add to the three bounds, and its closest pair.
struct RowBounds {
  double mechanics = 0.0;  // sum_j kappa_ij (1/m_i + 1/sqrt(m_i m_j))
  double heat = 0.0;       // sum_j a_ij k_upper (c_i + c_j)
  double rate = 0.0;       // sum_j a_ij k_ij (times c_i: the diagonal)
  double r2_min = std::numeric_limits<double>::infinity();
};

// The columns and constants every row reads. c = 1 / (sigma m) and 1 / sqrt(m)
// are per particle, computed once, so that a pair takes one square root and
// two divisions (1 / r, and the symmetric norm's, computed whatever the norm;
// three with per-particle k's harmonic mean) where it took two and about ten.
struct StabilityInputs {
  const double *x, *y, *z, *psi, *n_nb, *k_col, *inv_sqrt_m, *c_col;
  const std::int32_t* material;
  const pair::MixedCoefficients* table;
  std::size_t materials;
  double Lx, Ly, Lz, iLx, iLy, iLz;
  pair::PairCoefficients uniform_pc;
  double m, n, inv_n_minus_m, mn_over_n_minus_m;
  int int_m, int_n;  // m and n, for int_power
  bool cubic, smooth, symmetric;
  double conductivity, geometric_factor, k_bound;
  ConductivityTensor tensor;
};

// Row i's pairs in one omp simd sweep: every term is computed for each listed
// pair and kept only inside the cutoff. E, Mixed and C change what a pair
// reads (the exponent loops, the mixing table, the conductivity column), so
// they are compile-time; the rest are loop-invariant selects. GCC 12
// vectorises the rows of one material with m = 2, n = 4 (the scenes' and the
// benchmarks'); int_power's loops and the table's gathers keep the others scalar.
template <Exponents E, bool Mixed, Conduction C>
RowBounds row_bounds(const StabilityInputs& in, std::size_t i, const std::uint32_t* row, std::uint32_t count) {
  // Local copies: GCC reloads a member pointer in the loop, which stops it vectorising.
  const double *x = in.x, *y = in.y, *z = in.z, *psi = in.psi, *n_nb = in.n_nb, *k_col = in.k_col;
  const double *inv_sqrt_m = in.inv_sqrt_m, *c_col = in.c_col;
  const std::int32_t* material = in.material;
  const double Lx = in.Lx, Ly = in.Ly, Lz = in.Lz, iLx = in.iLx, iLy = in.iLy, iLz = in.iLz;
  const double m = in.m, n = in.n, inv_n_minus_m = in.inv_n_minus_m, mn_over_n_minus_m = in.mn_over_n_minus_m;
  // The model's switches as 1.0 or 0.0: GCC 12 vectorises a select on a double
  // comparison, not on a loop-invariant bool (nor on two comparisons joined).
  const double cubic = in.cubic ? 1.0 : 0.0, smooth = in.smooth ? 1.0 : 0.0, symmetric = in.symmetric ? 1.0 : 0.0;
  const double conductivity = in.conductivity, geometric_factor = in.geometric_factor, k_bound = in.k_bound;
  const pair::PairCoefficients uniform_pc = in.uniform_pc;
  const int int_m = in.int_m, int_n = in.int_n;
  const ConductivityTensor tensor = in.tensor;
  const double xi = x[i], yi = y[i], zi = z[i], psi_i = psi[i], n_i = n_nb[i];
  const double inv_n_i = 1.0 / n_i, c_i = c_col[i], isq_i = inv_sqrt_m[i], inv_m_i = isq_i * isq_i;
  const double k_i = C == Conduction::per_particle ? k_col[i] : 0.0;
  const pair::MixedCoefficients* table_i =
      Mixed ? in.table + static_cast<std::size_t>(material[i]) * in.materials : nullptr;
  double mechanics = 0.0, heat = 0.0, rate = 0.0, r2_min = std::numeric_limits<double>::infinity();
#pragma omp simd reduction(+ : mechanics, heat, rate) reduction(min : r2_min)
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t j = row[k];
    double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
    dx -= Lx * std::nearbyint(dx * iLx);
    dy -= Ly * std::nearbyint(dy * iLy);
    dz -= Lz * std::nearbyint(dz * iLz);
    const double r2 = dx * dx + dy * dy + dz * dz;
    pair::PairCoefficients mixed_pc{};
    if constexpr (Mixed) mixed_pc = pair::coefficients_at(table_i[material[j]], psi_i, psi[j]);
    const pair::PairCoefficients& pc = Mixed ? mixed_pc : uniform_pc;
    const pair::Geometry& g = pc.geometry;
    const bool inside = r2 < g.cutoff2;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r, inv_r2 = inv_r * inv_r;
    double srm, srn;
    if constexpr (E == Exponents::m2n4) {
      srm = g.r_o2 * inv_r2;
      srn = srm * srm;
    } else {
      const double sr = g.r_o * inv_r;
      srm = pair::int_power(sr, int_m);
      srn = pair::int_power(sr, int_n);
    }
    // The m-n shape per unit depth and its first two derivatives in r.
    const double phi = (m * srn - n * srm) * inv_n_minus_m;
    const double d1 = mn_over_n_minus_m * (srm - srn) * inv_r;
    const double d2 = mn_over_n_minus_m * ((n + 1) * srn - (m + 1) * srm) * inv_r2;
    // The weighted pair U = e w phi: its Hessian has eigenvalues U'' (along the
    // bond) and U'/r (across), so |U''| + |U'|/r bounds it. The weight's own
    // curvature matters: with r_a = r_o the first shell sits where w'' jumps
    // from 0 to -6 / (r_b - r_a)^2, which at r_b = 1.3 r_o is 8 times phi''.
    // A pair at r_a (a perfect lattice, up to round-off) takes the stiffer side.
    const pair::WeightValue wv = pair::cubic_weight(r, g);
    const double t = simd::max(0.0, (r - g.r_a) * g.inv_width);
    const double w = cubic > 0.0 ? wv.w : 1.0, dw = cubic > 0.0 ? wv.dw_dr : 0.0;
    const double below_b = t < 1.0 ? cubic * (12.0 * t - 6.0) * g.inv_width * g.inv_width : 0.0;
    const double ddw = r > g.r_a * (1.0 - 1e-9) ? below_b : 0.0;
    const double u2 = std::abs(ddw * phi + 2.0 * dw * d1 + w * d2);
    const double u1 = std::abs(dw * phi + w * d1) * inv_r;
    const double kappa = std::abs(pair::depth(psi_i, psi[j], pc.two_h_e_o, pc.inv_2h)) * (u2 + u1);
    mechanics += inside ? kappa * (inv_m_i + isq_i * inv_sqrt_m[j]) : 0.0;

    const double norm = symmetric > 0.0 ? pair::symmetric_scale(n_i, n_nb[j]) : inv_n_i;
    double k_ij = conductivity;
    if constexpr (C == Conduction::per_particle) k_ij = pair::harmonic_mean(k_i, k_col[j]);
    if constexpr (C == Conduction::tensor) k_ij = tensor.along(dx, dy, dz) * inv_r2;
    // The upper bound takes the tensor's largest k; the diagonal, a lower
    // bound on the rate, needs the pair's own.
    const double k_upper = C == Conduction::tensor ? k_bound : k_ij;
    const double a_ij = geometric_factor * (smooth > 0.0 ? w : 1.0) * norm * inv_r2;
    heat += inside ? a_ij * k_upper * (c_i + c_col[j]) : 0.0;
    rate += inside ? a_ij * k_ij : 0.0;
    r2_min = simd::min(r2_min, inside ? r2 : std::numeric_limits<double>::infinity());
  }
  return {mechanics, heat, rate, r2_min};
}

template <Exponents E, bool Mixed, Conduction C>
void all_rows(const StabilityInputs& in, const NeighbourList& list, double& omega2, double& lambda,
              double& diagonal, double& r2_min) {
  const std::size_t n = list.size();
#pragma omp parallel for schedule(static) reduction(max : omega2, lambda, diagonal) reduction(min : r2_min)
  for (std::size_t i = 0; i < n; ++i) {
    const RowBounds b = row_bounds<E, Mixed, C>(in, i, list.row(i), list.count(i));
    omega2 = std::max(omega2, b.mechanics);
    lambda = std::max(lambda, b.heat);
    diagonal = std::max(diagonal, in.c_col[i] * b.rate);
    r2_min = std::min(r2_min, b.r2_min);
  }
}

template <Exponents E, bool Mixed>
void all_rows_for(Conduction conduction, const StabilityInputs& in, const NeighbourList& list, double& omega2,
                  double& lambda, double& diagonal, double& r2_min) {
  switch (conduction) {
    case Conduction::uniform: return all_rows<E, Mixed, Conduction::uniform>(in, list, omega2, lambda, diagonal, r2_min);
    case Conduction::per_particle:
      return all_rows<E, Mixed, Conduction::per_particle>(in, list, omega2, lambda, diagonal, r2_min);
    case Conduction::tensor: return all_rows<E, Mixed, Conduction::tensor>(in, list, omega2, lambda, diagonal, r2_min);
  }
}

}  // namespace

StabilityEstimate estimate_stability(const ParticleStore& s, const Box& box, const PairModel& model,
                                     const NeighbourList& list) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::MixingTable table = pair::MixingTable::from(model);
  const Conduction conduction = conduction_for(model, s.has_conductivity());
  const Material& p = model.material;
  const std::size_t n = s.size();
  if (list.size() != n) throw std::logic_error("stability estimate: neighbour list is out of date");

  std::vector<double> inv_sqrt_m(n), c_col(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double sigma = s.has_specific_heat() ? s.specific_heat[i] : p.specific_heat;
    inv_sqrt_m[i] = 1.0 / std::sqrt(s.mass[i]);
    c_col[i] = 1.0 / (sigma * s.mass[i]);
  }
  StabilityInputs in{};
  in.x = s.x.data(), in.y = s.y.data(), in.z = s.z.data(), in.psi = s.psi.data(), in.n_nb = s.n_neighbours.data();
  in.k_col = s.conductivity.data(), in.inv_sqrt_m = inv_sqrt_m.data(), in.c_col = c_col.data();
  in.material = s.material.data(), in.table = table.pairs.data(), in.materials = table.materials;
  in.Lx = box.image_length(0), in.Ly = box.image_length(1), in.Lz = box.image_length(2);
  in.iLx = box.inverse_image_length(0), in.iLy = box.inverse_image_length(1), in.iLz = box.inverse_image_length(2);
  in.uniform_pc = {c.two_h_e_o, c.inv_2h, c.geometry};
  in.m = p.m, in.n = p.n, in.int_m = p.m, in.int_n = p.n;
  in.inv_n_minus_m = 1.0 / (in.n - in.m), in.mn_over_n_minus_m = in.m * in.n * in.inv_n_minus_m;
  in.cubic = p.weight == WeightKind::cubic;
  in.smooth = model.heat_weight == HeatWeight::smooth;
  in.symmetric = model.heat_scaling == HeatScaling::symmetric;
  in.conductivity = p.conductivity, in.geometric_factor = c.geometric_factor;
  in.tensor = c.tensor, in.k_bound = c.tensor.bound();

  double omega2 = 0.0, lambda = 0.0, diagonal = 0.0, r2_min = std::numeric_limits<double>::infinity();
  const bool m2n4 = p.m == 2 && p.n == 4;
  if (model.mixed_pairs()) {
    if (m2n4) {
      all_rows_for<Exponents::m2n4, true>(conduction, in, list, omega2, lambda, diagonal, r2_min);
    } else {
      all_rows_for<Exponents::general, true>(conduction, in, list, omega2, lambda, diagonal, r2_min);
    }
  } else if (m2n4) {
    all_rows_for<Exponents::m2n4, false>(conduction, in, list, omega2, lambda, diagonal, r2_min);
  } else {
    all_rows_for<Exponents::general, false>(conduction, in, list, omega2, lambda, diagonal, r2_min);
  }

  const double inf = std::numeric_limits<double>::infinity();
  StabilityEstimate e;
  e.dt_mechanics = omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : inf;
  e.dt_heat = lambda > 0.0 ? 2.0 / lambda : inf;
  e.dt_heat_diverges = diagonal > 0.0 ? 2.0 / diagonal : inf;
  e.r_min = std::sqrt(r2_min);
  return e;
}

}  // namespace molten
