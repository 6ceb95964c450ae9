#include "core/analysis/continuum_check.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/lattice.hpp"
#include "core/simulation.hpp"

namespace molten::analysis {

double bulk_diffusivity_factor(HeatScaling scaling, int dimension) {
  return scaling == HeatScaling::dimension || dimension == 2 ? 1.0 : 2.0 / 3.0;
}

double low_modes(const Vec3& s, int dimension) {
  const double tau = 2.0 * std::numbers::pi;
  double f = 0.1 * std::cos(tau * s[0]) + 0.06 * std::sin(tau * s[1] + 0.3) +
             0.04 * std::cos(tau * (s[0] + 2.0 * s[1]) + 1.1);
  if (dimension == 3) f += 0.05 * std::sin(tau * s[2] + 0.7) + 0.03 * std::cos(tau * (s[0] - s[1] + s[2]) + 0.2);
  return 1.0 + f;
}

ContinuumError compare_with_continuum(const ContinuumCase& c) {
  LatticeSpec spec;
  spec.kind = c.dimension == 2 ? LatticeKind::hex_sheet : LatticeKind::fcc;
  spec.cells = c.cells;
  spec.mass = c.mass;
  spec.spacing = c.material.r_o;
  ParticleStore store;
  add_lattice(store, spec);
  const Box box = lattice_box(spec);
  // Sites sit at multiples of half the cell edges, so 2 nodes per cell edge hold them all.
  std::array<int, 3> nodes{};
  for (int a = 0; a < 3; ++a) nodes[a] = 2 * c.cells[a];
  const Grid grid = Grid::over(box, nodes, c.dimension);

  const PeriodicField theta0 = c.theta0 ? c.theta0 : [d = c.dimension](const Vec3& s) { return low_modes(s, d); };
  const double sigma = c.material.specific_heat;
  const Vec3 L = box.lengths();
  for (std::size_t i = 0; i < store.size(); ++i) {
    Vec3 s = (store.position(i) - box.lo()).cwiseQuotient(L);
    if (c.dimension == 2) s[2] = 0.0;  // as at the grid's nodes
    store.psi[i] = sigma * store.mass[i] * theta0(s);
  }

  PairModel model;
  model.material = c.material;
  model.heat_scaling = c.scaling;
  model.dimension = c.dimension;
  IntegratorSettings integrator;
  integrator.mechanics = false;
  integrator.dt = c.dt;
  Simulation sim(store, box, model, integrator);
  if (c.dt > sim.stability().dt_heat) throw std::invalid_argument("compare_with_continuum: dt above the heat limit");
  const long steps = std::lround(c.time / c.dt);
  sim.run(steps);

  const ParticleStore& now = sim.store();  // reordered, not moved
  auto error_norms = [&](double factor) {
    ErrorNorms norms;
    norms.diffusivity = factor * c.material.conductivity / (sigma * c.mass);
    SpectralHeat reference(grid, norms.diffusivity);
    reference.set(theta0);
    reference.advance(sim.time());
    const std::vector<double> expected = interpolate_to_particles(grid, reference.field(), now);
    double sum2 = 0.0;
    for (std::size_t i = 0; i < now.size(); ++i) {
      const double err = std::abs(now.psi[i] / (sigma * now.mass[i]) - expected[i]);
      sum2 += err * err;
      norms.max = std::max(norms.max, err);
    }
    norms.rms = std::sqrt(sum2 / static_cast<double>(now.size()));
    return norms;
  };
  ContinuumError e;
  e.nominal = error_norms(1.0);
  e.bulk = error_norms(bulk_diffusivity_factor(c.scaling, c.dimension));
  e.time = sim.time();
  e.particles = now.size();
  e.steps = steps;
  return e;
}

}  // namespace molten::analysis
