#include "kernels/reference/pair_kernel.hpp"

#include "kernels/pair_formulas.hpp"

namespace molten::reference {
namespace {

double temperature_of(const ParticleStore& s, const PairModel& model, std::size_t i) {
  const double sigma = s.has_specific_heat() ? s.specific_heat[i] : model.material.specific_heat;
  return pair::temperature(s.psi[i], sigma, s.mass[i]);
}

template <WeightKind W>
pair::PairTerms terms_for(Validity v, double r2, double e, const pair::Constants& c) {
  switch (v) {
    case Validity::error: return pair::thermoelastic_terms<Exponents::general, W, Validity::error>(r2, e, c);
    case Validity::clamp: return pair::thermoelastic_terms<Exponents::general, W, Validity::clamp>(r2, e, c);
    case Validity::gas: return pair::thermoelastic_terms<Exponents::general, W, Validity::gas>(r2, e, c);
  }
  return {0.0, 0.0};
}

pair::PairTerms terms(const PairModel& model, double r2, double e, const pair::Constants& c) {
  if (model.material.weight == WeightKind::cubic) return terms_for<WeightKind::cubic>(model.material.validity, r2, e, c);
  return terms_for<WeightKind::none>(model.material.validity, r2, e, c);
}

double damping(const PairModel& model, double r2, double dv_dot_d, const pair::Constants& c) {
  if (model.material.weight == WeightKind::cubic) return pair::damping_over_r2<WeightKind::cubic>(r2, dv_dot_d, c);
  return pair::damping_over_r2<WeightKind::none>(r2, dv_dot_d, c);
}

}  // namespace

KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& s, const NeighbourSets& sets) {
  const pair::Constants c = pair::Constants::from(model);
  const std::size_t n = s.size();

  // N_i: the listed neighbours inside the cutoff (the membership rule of pair_model.hpp).
  std::vector<std::vector<std::uint32_t>> members(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t j : sets[i]) {
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      if (d.squaredNorm() < c.cutoff2) members[i].push_back(j);
    }
    s.n_neighbours[i] = static_cast<double>(members[i].size());
  }

  double energy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 force = Vec3::Zero();
    double heat = 0.0;
    const double theta_i = temperature_of(s, model, i);
    for (std::uint32_t j : members[i]) {
      const Vec3 d = box.minimum_image(s.position(j) - s.position(i));
      const double r2 = d.squaredNorm();
      const double e = pair::depth(s.psi[i], s.psi[j], c);
      const pair::PairTerms t = terms(model, r2, e, c);
      const double dv_dot_d = (s.velocity(j) - s.velocity(i)).dot(d);
      force += (t.force_over_r + damping(model, r2, dv_dot_d, c)) * d;
      if (j > i) energy += t.energy;  // each pair once

      double flow = pair::heat_term(theta_i, temperature_of(s, model, j), r2);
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
    s.heat_rate[i] = c.heat_factor * heat;
  }
  return {energy};
}

KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& store) {
  const double rc = model.cutoff();
  return pair_kernel(model, box, store, brute_force_neighbours(store, box, rc * rc));
}

}  // namespace molten::reference
