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
  double omega2 = 0.0, lambda = 0.0, r2_min = std::numeric_limits<double>::infinity();

#pragma omp parallel for schedule(static) reduction(max : omega2, lambda) reduction(min : r2_min)
  for (std::size_t i = 0; i < n; ++i) {
    const double sigma_i = s.has_specific_heat() ? s.specific_heat[i] : p.specific_heat;
    const double c_i = 1.0 / (sigma_i * s.mass[i]);
    double mech_i = 0.0, heat_i = 0.0;
    for (std::uint32_t k = 0; k < list.count(i); ++k) {
      const std::uint32_t j = list.neighbour(i, k);
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const double r2 = d.squaredNorm();
      const pair::PairCoefficients pc =
          pair::coefficients_for(mixed, c, table, s.material[i], s.material[j], s.psi[i], s.psi[j]);
      if (!(r2 < pc.geometry.cutoff2)) continue;
      r2_min = std::min(r2_min, r2);
      const double r = std::sqrt(r2);
      const double sr = pc.geometry.r_o / r;
      // |phi''| and |phi'|/r per unit depth, unweighted m-n.
      const double d2 = std::abs(mm * nn * ((nn + 1) * std::pow(sr, nn) - (mm + 1) * std::pow(sr, mm))) /
                        ((nn - mm) * r2);
      const double d1 = std::abs(mm * nn * (std::pow(sr, mm) - std::pow(sr, nn))) / ((nn - mm) * r2);
      const double w = p.weight == WeightKind::cubic ? pair::cubic_weight(r, pc.geometry).w : 1.0;
      const double kappa = w * std::abs(pair::depth(s.psi[i], s.psi[j], pc.two_h_e_o, pc.inv_2h)) * (d2 + d1);
      mech_i += kappa * (1.0 / s.mass[i] + 1.0 / std::sqrt(s.mass[i] * s.mass[j]));

      const double sigma_j = s.has_specific_heat() ? s.specific_heat[j] : p.specific_heat;
      const double c_j = 1.0 / (sigma_j * s.mass[j]);
      const double norm = model.heat_scaling == HeatScaling::symmetric
                              ? pair::symmetric_scale(s.n_neighbours[i], s.n_neighbours[j])
                              : 1.0 / s.n_neighbours[i];
      const double heat_weight = model.heat_weight == HeatWeight::smooth ? w : 1.0;
      const double k_ij = conduction == Conduction::uniform        ? p.conductivity
                          : conduction == Conduction::per_particle ? pair::harmonic_mean(s.conductivity[i], s.conductivity[j])
                                                                   : c.tensor.bound();
      heat_i += c.geometric_factor * k_ij * heat_weight * norm / r2 * (c_i + c_j);
    }
    omega2 = std::max(omega2, mech_i);
    lambda = std::max(lambda, heat_i);
  }

  const double inf = std::numeric_limits<double>::infinity();
  StabilityEstimate e;
  e.dt_mechanics = omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : inf;
  e.dt_heat = lambda > 0.0 ? 2.0 / lambda : inf;
  e.r_min = std::sqrt(r2_min);
  return e;
}

}  // namespace molten
