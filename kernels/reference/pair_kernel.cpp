#include "kernels/reference/pair_kernel.hpp"

#include "kernels/features.hpp"
#include "kernels/pair_formulas.hpp"

namespace molten::reference {
namespace {

double temperature_of(const ParticleStore& s, const PairModel& model, std::size_t i) {
  const double sigma = s.has_specific_heat() ? s.specific_heat[i] : model.material.specific_heat;
  return pair::temperature(s.psi[i], sigma, s.mass[i]);
}

template <WeightKind W>
pair::PairTerms terms_for(Validity v, double r2, double e, const pair::Geometry& g, const pair::Constants& c) {
  switch (v) {
    case Validity::error: return pair::thermoelastic_terms<Exponents::general, W, Validity::error>(r2, e, g, c);
    case Validity::clamp: return pair::thermoelastic_terms<Exponents::general, W, Validity::clamp>(r2, e, g, c);
    case Validity::gas: return pair::thermoelastic_terms<Exponents::general, W, Validity::gas>(r2, e, g, c);
  }
  return {0.0, 0.0};
}

pair::PairTerms terms(const PairModel& model, double r2, double e, const pair::Geometry& g,
                      const pair::Constants& c) {
  if (model.material.weight == WeightKind::cubic) return terms_for<WeightKind::cubic>(model.material.validity, r2, e, g, c);
  return terms_for<WeightKind::none>(model.material.validity, r2, e, g, c);
}

double damping(const PairModel& model, double r2, double dv_dot_d, const pair::Geometry& g,
               const pair::Constants& c) {
  if (model.material.weight == WeightKind::cubic) return pair::damping_over_r2<WeightKind::cubic>(r2, dv_dot_d, g, c);
  return pair::damping_over_r2<WeightKind::none>(r2, dv_dot_d, g, c);
}

pair::PairCoefficients coefficients(const PairModel& model, const pair::Constants& c, const pair::MixingTable& table,
                                    const ParticleStore& s, std::size_t i, std::size_t j) {
  return pair::coefficients_for(model.mixed_pairs(), c, table, s.material[i], s.material[j], s.psi[i], s.psi[j]);
}

}  // namespace

KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& s, const NeighbourSets& sets) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::MixingTable table = pair::MixingTable::from(model);
  const Conduction conduction = conduction_for(model, s.has_conductivity());
  const bool smooth = model.heat_weight == HeatWeight::smooth;
  const std::size_t n = s.size();

  // N_i: the listed neighbours inside the pair's cutoff (the membership rule of
  // pair_model.hpp); n_i counts them, or sums their weights for the smooth heat sum.
  std::vector<std::vector<std::uint32_t>> members(n);
  for (std::size_t i = 0; i < n; ++i) {
    double n_i = 0.0;
    for (std::uint32_t j : sets[i]) {
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const pair::Geometry g = coefficients(model, c, table, s, i, j).geometry;
      if (!(d.squaredNorm() < g.cutoff2)) continue;
      members[i].push_back(j);
      n_i += smooth ? pair::cubic_weight(d.norm(), g).w : 1.0;
    }
    s.n_neighbours[i] = n_i;
  }

  double energy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 force = Vec3::Zero();
    double heat = 0.0;
    const double theta_i = temperature_of(s, model, i);
    for (std::uint32_t j : members[i]) {
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const double r2 = d.squaredNorm();
      const pair::PairCoefficients pc = coefficients(model, c, table, s, i, j);
      const double e = pair::depth(s.psi[i], s.psi[j], pc.two_h_e_o, pc.inv_2h);
      const pair::PairTerms t = terms(model, r2, e, pc.geometry, c);
      const double dv_dot_d = (s.velocity(j) - s.velocity(i)).dot(d);
      force += (t.force_over_r + damping(model, r2, dv_dot_d, pc.geometry, c)) * d;
      if (j > i) energy += t.energy;  // each pair once

      double flow = pair::heat_term(theta_i, temperature_of(s, model, j), r2);
      if (smooth) flow *= pair::cubic_weight(std::sqrt(r2), pc.geometry).w;
      if (conduction == Conduction::per_particle) flow *= pair::harmonic_mean(s.conductivity[i], s.conductivity[j]);
      if (conduction == Conduction::tensor) flow *= c.tensor.along(d[0], d[1], d[2]) / r2;
      if (model.heat_scaling == HeatScaling::symmetric) {
        flow *= pair::symmetric_scale(s.n_neighbours[i], s.n_neighbours[j]);
      } else {
        flow /= s.n_neighbours[i];
      }
      heat += flow;
    }
    s.fx[i] = force[0];
    s.fy[i] = force[1];
    s.fz[i] = force[2];
    s.heat_rate[i] = (conduction == Conduction::uniform ? c.heat_factor : c.geometric_factor) * heat;
  }
  return {energy};
}

KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& store) {
  const double rc = model.cutoff();
  return pair_kernel(model, box, store, brute_force_neighbours(store, box, rc * rc));
}

}  // namespace molten::reference
