#include "nve_drift.hpp"

#include <algorithm>
#include <cmath>

#include "core/lattice.hpp"
#include "core/random.hpp"
#include "core/simulation.hpp"

namespace molten::analysis {

NveDrift measure_nve_drift(const NveDriftSettings& settings, const std::function<void(long, double)>& progress) {
  LatticeSpec spec;
  spec.kind = LatticeKind::fcc;
  spec.cells = {settings.cells, settings.cells, settings.cells};
  spec.jitter = settings.jitter;
  spec.seed = settings.seed;
  ParticleStore store;
  add_lattice(store, spec);
  Random rng(settings.seed + 1);
  for (std::size_t i = 0; i < store.size(); ++i) {
    store.vx[i] = rng.uniform(-settings.speed, settings.speed);
    store.vy[i] = rng.uniform(-settings.speed, settings.speed);
    store.vz[i] = rng.uniform(-settings.speed, settings.speed);
  }
  PairModel model;
  model.material.r_b = settings.r_b;
  model.material.r_a = settings.r_a;
  IntegratorSettings integrator;
  integrator.heat = false;

  NveDrift out;
  out.particles = store.size();
  const Box box = lattice_box(spec);
  out.dt_estimate = Simulation(store, box, model, integrator).stability().dt_mechanics;
  out.dt = integrator.dt = settings.fraction * out.dt_estimate;
  out.duration = static_cast<double>(settings.steps) * out.dt;
  Simulation sim(std::move(store), box, model, integrator);
  const double n = static_cast<double>(out.particles);
  out.energy0 = sim.energies().mechanical();

  // Least-squares slope of (E - E0) / N over t, from running sums.
  double st = 0.0, sd = 0.0, stt = 0.0, std_ = 0.0, count = 0.0, kinetic = 0.0;
  for (long done = 0; done < settings.steps;) {
    const long chunk = std::min(settings.sample_every, settings.steps - done);
    sim.run(chunk);
    done += chunk;
    const Energies e = sim.energies();
    const double t = sim.time(), d = (e.mechanical() - out.energy0) / n;
    st += t, sd += d, stt += t * t, std_ += t * d, count += 1.0;
    kinetic += e.kinetic / n;
    out.max_deviation = std::max(out.max_deviation, std::abs(d));
    out.final_deviation = d;
    if (progress) progress(done, d);
  }
  if (count > 1.0) out.drift_rate = (count * std_ - st * sd) / (count * stt - st * st);
  if (count > 0.0) out.kinetic_mean = kinetic / count;
  return out;
}

}  // namespace molten::analysis
