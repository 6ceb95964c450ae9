#include "demo.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "lattice.hpp"

namespace molten {

Simulation make_demo(const DemoSettings& d) {
  LatticeSpec spec;
  spec.kind = LatticeKind::fcc;
  spec.cells = {d.cells_x, d.cells_yz, d.cells_yz};
  spec.jitter = 0.01;
  ParticleStore store;
  add_lattice(store, spec);
  const Box box = lattice_box(spec);
  const double hot_end = box.lo()[0] + box.lengths()[0] / 8.0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (box.wrap(store.x[i], 0) < hot_end) store.psi[i] = d.hot_psi;
  }
  PairModel model;
  model.material.conductivity = d.conductivity;
  model.material.r_b = d.r_b;
  IntegratorSettings integrator;
  integrator.dt = d.dt;
  return Simulation(std::move(store), box, model, integrator, NeighbourSettings{}, d.path);
}

void run_demo(const DemoSettings& d, std::FILE* out) {
  Simulation sim = make_demo(d);
  const StabilityEstimate est = sim.stability();
  fmt::print(out, "molten demo: heated FCC block, {} particles, {} path, dt = {}, r_b = {} r_o\n",
             sim.store().size(), to_string(sim.path()), d.dt, d.r_b);
  fmt::print(out, "stability estimate: dt_mechanics < {:.4g}, dt_heat < {:.4g} (heat substeps needed: {})\n",
             est.dt_mechanics, est.dt_heat, est.heat_substeps_for(d.dt));
  fmt::print(out, "temperature profile along x, {} slabs (the hot slab starts at the left end):\n", d.slabs);
  fmt::print(out, "{:>7} {:>8} {:>8} {:>8} {:>11}  profile\n", "step", "time", "T_mean", "T_max", "E_K+E_P");

  const auto report = [&](double wall) {
    const Energies e = sim.energies();
    const ParticleStore& s = sim.store();
    const Box& box = sim.box();
    std::vector<double> sum(d.slabs, 0.0), count(d.slabs, 0.0);
    double t_max = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double t = s.psi[i] / (sim.model().material.specific_heat * s.mass[i]);
      const double u = (box.wrap(s.x[i], 0) - box.lo()[0]) / box.lengths()[0];
      const int slab = std::clamp(static_cast<int>(u * d.slabs), 0, d.slabs - 1);
      sum[slab] += t;
      count[slab] += 1.0;
      t_max = std::max(t_max, t);
    }
    fmt::print(out, "{:>7} {:>8.2f} {:>8.4f} {:>8.4f} {:>11.4f} ", sim.step_count(), sim.time(),
               e.thermal / static_cast<double>(s.size()), t_max, e.mechanical());
    for (int k = 0; k < d.slabs; ++k) fmt::print(out, " {:5.2f}", count[k] > 0 ? sum[k] / count[k] : 0.0);
    if (wall > 0.0) fmt::print(out, "   {:.3g} particle-steps/s", wall);
    fmt::print(out, "\n");
    std::fflush(out);
  };

  report(0.0);
  while (sim.step_count() < d.steps) {
    const long chunk = std::min(d.report_every, d.steps - sim.step_count());
    const auto start = std::chrono::steady_clock::now();
    sim.run(chunk);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report(static_cast<double>(chunk) * static_cast<double>(sim.store().size()) / seconds);
  }
}

}  // namespace molten
