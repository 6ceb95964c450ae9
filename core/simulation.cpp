#include "simulation.hpp"

#include <algorithm>

#include "kernels/reference/pair_kernel.hpp"

namespace molten {

const char* to_string(Path p) { return p == Path::parallel ? "parallel" : "reference"; }

NonFiniteError::NonFiniteError(long step_, const NonFinite& what)
    : std::runtime_error("non-finite " + what.quantity + " (" + std::to_string(what.value) + ") of particle id " +
                         std::to_string(what.id) + " at step " + std::to_string(step_) +
                         " (step 0 is the initial state); check the time step against the stability estimate and look for overlapping particles"),
      step(step_),
      where(what) {}

Simulation::Simulation(ParticleStore store, Box box, PairModel model, IntegratorSettings integrator,
                       NeighbourSettings neighbours, Path path)
    : store_(std::move(store)),
      box_(box),
      kernel_(model),
      integrator_(integrator),
      list_(model.cutoff(), neighbours),
      path_(path) {
  if (!(integrator_.dt > 0.0) || !std::isfinite(integrator_.dt)) {
    throw std::invalid_argument("integrator: dt must be positive and finite");
  }
  if (integrator_.heat_substeps < 1) throw std::invalid_argument("integrator: heat_substeps must be >= 1");
  const bool psi_zero = std::all_of(store_.psi.begin(), store_.psi.end(), [](double p) { return p == 0.0; });
  const bool heat = integrator_.heat && kernel_.model().material.conductivity > 0.0;
  integrator_.heat = heat;
  if (!integrator_.mechanics && !heat) {
    throw std::invalid_argument("integrator: with mechanics and heat both off there is nothing to integrate");
  }
  features_ = select_features(kernel_.model(), {integrator_.mechanics, heat, false}, psi_zero && !heat);
  heat_features_ = select_features(kernel_.model(), {false, true, false}, false);
  box_.require_minimum_image(list_.range());
  list_.build(store_, box_);
  evaluate(features_);
  check_finite();
}

void Simulation::evaluate(KernelFeatures features) {
  if (path_ == Path::parallel) {
    last_potential_ = kernel_(features, box_, list_, store_).potential_energy;
  } else {
    // The reference computes everything; keep only what the parallel kernel would write.
    const AlignedBuffer<double> fx = store_.fx, fy = store_.fy, fz = store_.fz, rate = store_.heat_rate;
    last_potential_ = reference::pair_kernel(kernel_.model(), box_, store_).potential_energy;
    if (!features.force) store_.fx = fx, store_.fy = fy, store_.fz = fz;
    if (!features.heat) store_.heat_rate = rate;
  }
}

void Simulation::step() {
  const double dt = integrator_.dt;
  const bool verlet = integrator_.scheme == Scheme::velocity_verlet;
  if (integrator_.mechanics) {
    kick_drift(store_, verlet ? 0.5 * dt : dt, dt);
    if (path_ == Path::parallel) list_.update(store_, box_);
  }
  if (integrator_.heat) {
    const int substeps = integrator_.heat_substeps;
    const double h = dt / substeps;
    heat_euler(store_, h);
    for (int s = 1; s < substeps; ++s) {
      evaluate(heat_features_);
      heat_euler(store_, h);
    }
  }
  evaluate(features_);
  if (integrator_.mechanics && verlet) kick(store_, 0.5 * dt);
  ++step_;
  time_ += dt;
  check_finite();
}

void Simulation::run(long steps) {
  for (long s = 0; s < steps; ++s) step();
}

void Simulation::check_finite() const {
  if (const auto bad = first_non_finite(store_)) throw NonFiniteError(step_, *bad);
}

Energies Simulation::energies() {
  KernelFeatures f = features_;
  f.force = true;
  f.energy = true;
  const AlignedBuffer<double> fx = store_.fx, fy = store_.fy, fz = store_.fz;
  const AlignedBuffer<double> rate = store_.heat_rate, n_nb = store_.n_neighbours;
  evaluate(canonical(f));
  store_.fx = fx, store_.fy = fy, store_.fz = fz;
  store_.heat_rate = rate, store_.n_neighbours = n_nb;

  Energies e;
  e.potential = last_potential_;
  for (std::size_t i = 0; i < store_.size(); ++i) {
    e.kinetic += 0.5 * store_.mass[i] * (store_.vx[i] * store_.vx[i] + store_.vy[i] * store_.vy[i] +
                                         store_.vz[i] * store_.vz[i]);
    e.thermal += store_.psi[i];
  }
  return e;
}

StabilityEstimate Simulation::stability() const {
  if (path_ == Path::parallel) return estimate_stability(store_, box_, kernel_.model(), list_);
  NeighbourList list(kernel_.model().cutoff(), {list_.settings().skin, 0});
  ParticleStore copy = store_;
  list.build(copy, box_);
  return estimate_stability(copy, box_, kernel_.model(), list);
}

}  // namespace molten
