#include "stability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/features.hpp"
#include "kernels/pair_formulas.hpp"

namespace molten {

int StabilityEstimate::heat_substeps_for(double dt, double safety) const {
  if (!std::isfinite(dt_heat)) return 1;
  return std::max(1, static_cast<int>(std::ceil(dt / (safety * dt_heat))));
}

StabilityEstimate estimate_stability(const ParticleStore& s, const Box& box, const PairModel& model,
                                     const NeighbourList& list) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::MixingTable table = pair::MixingTable::from(model);
  const Conduction conduction = conduction_for(model, s.has_conductivity());
  const bool mixed = model.mixed_pairs();
  const Material& p = model.material;
  const double mm = p.m, nn = p.n;
  const std::size_t n = s.size();
  double omega2 = 0.0, lambda = 0.0, diagonal = 0.0, r2_min = std::numeric_limits<double>::infinity();

#pragma omp parallel for schedule(static) reduction(max : omega2, lambda, diagonal) reduction(min : r2_min)
  for (std::size_t i = 0; i < n; ++i) {
    const double sigma_i = s.has_specific_heat() ? s.specific_heat[i] : p.specific_heat;
    const double c_i = 1.0 / (sigma_i * s.mass[i]);
    double mech_i = 0.0, heat_i = 0.0, a_i = 0.0;
    for (std::uint32_t k = 0; k < list.count(i); ++k) {
      const std::uint32_t j = list.neighbour(i, k);
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const double r2 = d.squaredNorm();
      const pair::PairCoefficients pc =
          pair::coefficients_for(mixed, c, table, s.material[i], s.material[j], s.psi[i], s.psi[j]);
      if (!(r2 < pc.geometry.cutoff2)) continue;
      r2_min = std::min(r2_min, r2);
      const double r = std::sqrt(r2);
      const double sr = pc.geometry.r_o / r, srm = pair::int_power(sr, p.m), srn = pair::int_power(sr, p.n);
      // The m-n shape per unit depth and its first two derivatives in r.
      const double phi = (mm * srn - nn * srm) / (nn - mm);
      const double d1 = mm * nn * (srm - srn) / ((nn - mm) * r);
      const double d2 = mm * nn * ((nn + 1) * srn - (mm + 1) * srm) / ((nn - mm) * r2);
      // The weighted pair U = e w phi: its Hessian has eigenvalues U'' (along the
      // bond) and U'/r (across), so |U''| + |U'|/r bounds it. The weight's own
      // curvature matters: with r_a = r_o the first shell sits where w'' jumps
      // from 0 to -6 / (r_b - r_a)^2, which at r_b = 1.3 r_o is 8 times phi''.
      // A pair at r_a (a perfect lattice, up to round-off) takes the stiffer side.
      double w = 1.0, dw = 0.0, ddw = 0.0;
      if (p.weight == WeightKind::cubic) {
        const pair::WeightValue wv = pair::cubic_weight(r, pc.geometry);
        const double t = std::max(0.0, (r - pc.geometry.r_a) * pc.geometry.inv_width);
        const bool curved = r > pc.geometry.r_a * (1.0 - 1e-9) && t < 1.0;
        w = wv.w;
        dw = wv.dw_dr;
        ddw = curved ? (12.0 * t - 6.0) * pc.geometry.inv_width * pc.geometry.inv_width : 0.0;
      }
      const double u2 = std::abs(ddw * phi + 2.0 * dw * d1 + w * d2);
      const double u1 = std::abs(dw * phi + w * d1) / r;
      const double kappa = std::abs(pair::depth(s.psi[i], s.psi[j], pc.two_h_e_o, pc.inv_2h)) * (u2 + u1);
      mech_i += kappa * (1.0 / s.mass[i] + 1.0 / std::sqrt(s.mass[i] * s.mass[j]));

      const double sigma_j = s.has_specific_heat() ? s.specific_heat[j] : p.specific_heat;
      const double c_j = 1.0 / (sigma_j * s.mass[j]);
      const double norm = model.heat_scaling == HeatScaling::symmetric
                              ? pair::symmetric_scale(s.n_neighbours[i], s.n_neighbours[j])
                              : 1.0 / s.n_neighbours[i];
      const double heat_weight = model.heat_weight == HeatWeight::smooth ? w : 1.0;
      const double k_ij = conduction == Conduction::uniform        ? p.conductivity
                          : conduction == Conduction::per_particle ? pair::harmonic_mean(s.conductivity[i], s.conductivity[j])
                                                                   : c.tensor.along(d[0], d[1], d[2]) / r2;
      // The upper bound takes the tensor's largest k; the diagonal, a lower
      // bound on the rate, needs the pair's own.
      const double k_upper = conduction == Conduction::tensor ? c.tensor.bound() : k_ij;
      const double a_ij = c.geometric_factor * heat_weight * norm / r2;
      heat_i += a_ij * k_upper * (c_i + c_j);
      a_i += a_ij * k_ij;
    }
    omega2 = std::max(omega2, mech_i);
    lambda = std::max(lambda, heat_i);
    diagonal = std::max(diagonal, c_i * a_i);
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
