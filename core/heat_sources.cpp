#include "heat_sources.hpp"

#include "block_sum.hpp"

namespace molten {

bool RegionSource::contains(const Vec3& x) const {
  if (shape == ObjectShape::box) return ((x - centre).cwiseAbs() - half_extent).maxCoeff() <= 0.0;
  return (x - centre).squaredNorm() <= radius * radius;
}

HeatLedger::HeatLedger(const std::vector<CollisionObject>& objects, const HeatSources& sources) {
  names_ = {"conduction imbalance", "dissipation"};
  for (const CollisionObject& o : objects) {
    if (o.heat) names_.push_back(o.name);
  }
  for (const RegionSource& r : sources.regions) names_.push_back(r.name);
  energy_.assign(names_.size(), 0.0);
}

double HeatLedger::total() const {
  double t = 0.0;
  for (double e : energy_) t += e;
  return t;
}

double HeatLedger::entered() const {
  double t = 0.0;
  for (double e : energy_) t += e > 0.0 ? e : 0.0;
  return t;
}

double HeatLedger::left() const {
  double t = 0.0;
  for (double e : energy_) t -= e < 0.0 ? e : 0.0;
  return t;
}

void HeatLedger::book(const std::vector<double>& power, double dt) {
  for (std::size_t k = 0; k < energy_.size() && k < power.size(); ++k) energy_[k] += dt * power[k];
}

std::vector<double> apply_heat_sources(ParticleStore& s, const std::vector<CollisionObject>& objects,
                                       const HeatSources& sources, double t, double particle_radius) {
  const std::size_t n = s.size();
  double* rate = s.heat_rate.data();
  const double* theta = s.theta.data();
  // Each term is added to heat_rate and summed in the same pass, so the ledger
  // books exactly what the particles receive.
  std::vector<double> power;
  power.push_back(block_sum(n, [&](std::size_t i) { return rate[i]; }));

  const double beta = sources.dissipation;
  power.push_back(beta > 0.0 ? block_sum(n, [&](std::size_t i) {
    const double d = -beta * theta[i];
    rate[i] += d;
    return d;
  })
                             : 0.0);

  for (const CollisionObject& obj : objects) {
    if (!obj.heat) continue;
    const double reach = particle_radius + obj.heat->contact_distance;
    const double temperature = obj.heat->temperature.at(t);
    const double g = obj.heat->conductance;
    const Vec3 centre = obj.path.position(t);
    power.push_back(block_sum(n, [&](std::size_t i) {
      if (!(obj.surface_about(s.position(i), centre).distance < reach)) return 0.0;
      const double d = g * (temperature - theta[i]);
      rate[i] += d;
      return d;
    }));
  }

  for (const RegionSource& r : sources.regions) {
    const double count =
        r.active(t) ? block_sum(n, [&](std::size_t i) { return r.contains(s.position(i)) ? 1.0 : 0.0; }) : 0.0;
    if (count == 0.0) {
      power.push_back(0.0);
      continue;
    }
    const double share = r.power / count;
    power.push_back(block_sum(n, [&](std::size_t i) {
      if (!r.contains(s.position(i))) return 0.0;
      rate[i] += share;
      return share;
    }));
  }
  return power;
}

}  // namespace molten
