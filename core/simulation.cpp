#include "simulation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/reference/pair_kernel.hpp"
#include "streaming_pass.hpp"

namespace molten {

const char* to_string(Path p) { return p == Path::parallel ? "parallel" : "reference"; }

NonFiniteError::NonFiniteError(long step_, const NonFinite& what)
    : NonFiniteError("non-finite " + what.quantity + " (" + std::to_string(what.value) + ") of particle id " +
                         std::to_string(what.id) + " at step " + std::to_string(step_) +
                         " (step 0 is the initial state); check the time step against the stability estimate and look for overlapping particles",
                     step_, what) {}

NonFiniteError::NonFiniteError(const std::string& message, long step_, const NonFinite& what)
    : std::runtime_error(message), step(step_), where(what) {}

UnstableError::UnstableError(long step_, const NonFinite& what, double dt, double dt_estimate)
    : NonFiniteError(fmt::format("unstable: particle id {} moved {:.3g} r_o in one step at step {}, more than {} r_o "
                                 "(dt = {:.4g}, stability estimate {:.4g} at the step's start): reduce dt",
                                 what.id, what.value, step_, kMaxDriftPerStep, dt, dt_estimate),
                     step_, what) {}

ValidityError::ValidityError(long step_, ParticleId id_, double psi, double limit)
    : std::runtime_error("particle id " + std::to_string(id_) + " reached psi = " + std::to_string(psi) +
                         " at step " + std::to_string(step_) + ", at or above h e_o = " + std::to_string(limit) +
                         ", where the potential inverts (eq. 6.13); choose validity = \"clamp\" or \"gas\" "
                         "to heat through it, or heat less"),
      step(step_),
      id(id_) {}

Simulation::Simulation(ParticleStore store, Box box, PairModel model, IntegratorSettings integrator,
                       NeighbourSettings neighbours, Path path, Environment environment)
    : Simulation(Resuming{}, std::move(store), box, std::move(model), integrator, neighbours, path,
                 std::move(environment)) {
  check_initial_validity();
  list_.build(store_, box_);
  check_separations();
  evaluate(features_);
  check_finite();
}

Simulation::Simulation(Resuming, ParticleStore store, Box box, PairModel model, IntegratorSettings integrator,
                       NeighbourSettings neighbours, Path path, Environment environment)
    : store_(std::move(store)),
      box_(box),
      kernel_(model),
      integrator_(integrator),
      list_(model.cutoff(), neighbours),
      path_(path),
      environment_(std::move(environment)),
      ledger_(environment_.objects, environment_.heat) {
  if (!(integrator_.dt > 0.0) || !std::isfinite(integrator_.dt)) {
    throw std::invalid_argument("integrator: dt must be positive and finite");
  }
  if (integrator_.heat_substeps < 1) throw std::invalid_argument("integrator: heat_substeps must be >= 1");
  // A particle of material a keeps every pair's depth positive while psi is
  // below min_b h_ab e_o,ab (the mixed values; h e_o itself with one material).
  const PairModel& m = kernel_.model();
  validity_limits_.assign(m.material_count(), std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < m.material_count(); ++a) {
    for (std::size_t b = 0; b < m.material_count(); ++b) {
      const MixedPair p = mix(m.material_at(a), m.material_at(b));
      validity_limits_[a] = std::min(validity_limits_[a], p.h * p.e_o);
    }
  }
  const bool psi_zero = std::all_of(store_.psi.begin(), store_.psi.end(), [](double p) { return p == 0.0; });
  // Heat flows by conduction or from sources; with neither, no heat code runs.
  const bool sources = environment_.heat.dissipation > 0.0 || !environment_.heat.regions.empty() ||
                       std::any_of(environment_.objects.begin(), environment_.objects.end(),
                                   [](const CollisionObject& o) { return o.heat.has_value(); });
  const bool heat = integrator_.heat && (kernel_.model().conducts() || sources);
  integrator_.heat = heat;
  if (!integrator_.mechanics && !heat) {
    throw std::invalid_argument("integrator: with mechanics and heat both off there is nothing to integrate");
  }
  const bool k_column = store_.has_conductivity();
  const Precision precision = integrator_.precision;
  features_ = select_features(kernel_.model(), {integrator_.mechanics, heat, false, precision}, psi_zero && !heat,
                              k_column);
  heat_features_ = select_features(kernel_.model(), {false, true, false, precision}, false, k_column);
  box_.require_minimum_image(list_.range());
}

Simulation Simulation::resume(RunState state, Box box, PairModel model, IntegratorSettings integrator,
                              NeighbourSettings neighbours, Path path, Environment environment) {
  Simulation sim(Resuming{}, std::move(state.store), box, std::move(model), integrator, neighbours, path,
                 std::move(environment));
  if (state.ledger.size() != sim.ledger_.size()) {
    throw std::invalid_argument("resume: the saved heat ledger has " + std::to_string(state.ledger.size()) +
                                " entries, the scene's " + std::to_string(sim.ledger_.size()));
  }
  sim.step_ = state.step;
  sim.time_ = state.time;
  sim.ledger_.energy() = std::move(state.ledger);
  sim.source_power_ = std::move(state.source_power);
  sim.list_.restore(sim.store_, sim.box_, std::move(state.built_x), std::move(state.built_y),
                    std::move(state.built_z), state.list_builds);
  sim.check_finite();
  return sim;
}

RunState Simulation::state() const {
  RunState s;
  s.store = store_;
  s.step = step_;
  s.time = time_;
  s.list_builds = list_.builds();
  s.built_x = list_.built_x();
  s.built_y = list_.built_y();
  s.built_z = list_.built_z();
  s.ledger = ledger_.energy();
  s.source_power = source_power_;
  return s;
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
    if (features.heat) update_temperatures(kernel_.model(), store_);
  }
  if (features.heat) {
    source_power_ = apply_heat_sources(store_, environment_.objects, environment_.heat, time_,
                                       environment_.particle_radius);
  }
}

void Simulation::step() {
  if (integrator_.heat && !heat_step_checked_) check_heat_step();
  heat_step_checked_ = true;
  const double dt = integrator_.dt;
  const bool verlet = integrator_.scheme == Scheme::velocity_verlet;
  const BodyForces& body = environment_.body;
  if (integrator_.mechanics) {
    check_drift(kick_drift(store_, verlet ? 0.5 * dt : dt, dt, body));
    resolve_contacts(store_, environment_.objects, time_ + dt, environment_.particle_radius);
    if (path_ == Path::parallel) list_.update(store_, box_);
  }
  if (integrator_.heat) {
    const int substeps = integrator_.heat_substeps;
    const double h = dt / substeps;
    const bool check = checks_validity();
    std::size_t invalid = store_.size();
    for (int s = 0; s < substeps; ++s) {
      if (s > 0) evaluate(heat_features_);
      // psi is final after the last update, which checks it as it writes it.
      if (check && s + 1 == substeps) {
        invalid = heat_euler_and_check(store_, h, validity_limits_.data());
      } else {
        heat_euler(store_, h);
      }
      ledger_.book(source_power_, h);
    }
    if (invalid < store_.size()) throw_invalid(step_ + 1, invalid);
  }
  ++step_;
  time_ += dt;
  evaluate(features_);
  // The closing kick is the step's last pass, so it probes every column
  // check_finite checks as it goes: one pass over v and F instead of two.
  if (integrator_.mechanics && verlet) {
    if (kick_and_probe(store_, 0.5 * dt, body)) check_finite();
  } else {
    check_finite();
  }
}

void Simulation::run(long steps) {
  for (long s = 0; s < steps; ++s) step();
}

bool Simulation::checks_validity() const {
  // Only a force on the particles depends on the depth e_ij.
  return kernel_.model().material.validity == Validity::error && features_.force && features_.thermoelastic;
}

void Simulation::throw_invalid(long step, std::size_t i) const {
  throw ValidityError(step, store_.id[i], store_.psi[i], validity_limits_[store_.material[i]]);
}

void Simulation::check_initial_validity() const {
  if (!checks_validity()) return;
  std::size_t first = store_.size();
  const double* psi = store_.psi.data();
  const std::int32_t* material = store_.material.data();
  const double* limit = validity_limits_.data();
#pragma omp parallel for schedule(static) reduction(min : first) if(streams_in_parallel(store_.size()))
  for (std::size_t i = 0; i < store_.size(); ++i) {
    if (psi[i] >= limit[material[i]] && i < first) first = i;
  }
  if (first < store_.size()) throw_invalid(0, first);
}

void Simulation::check_drift(double largest_v2) const {
  // Past the stability limit the energy grows for several steps before
  // anything overflows, and near the limit it may never overflow: particles
  // fly through each other with huge but finite speeds. The drift's speed is
  // the first sign, and the kick already has it.
  const PairModel& m = kernel_.model();
  double r_o = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < m.material_count(); ++a) r_o = std::min(r_o, m.material_at(a).r_o);
  const double dt = integrator_.dt, limit = kMaxDriftPerStep * r_o;
  if (!(largest_v2 * dt * dt > limit * limit)) return;  // a NaN speed is check_finite's
  std::size_t fastest = 0;
  for (std::size_t i = 1; i < store_.size(); ++i) {
    if (store_.velocity(i).squaredNorm() > store_.velocity(fastest).squaredNorm()) fastest = i;
  }
  // The estimate at the step's start: the drift taken back.
  ParticleStore before = store_;
  for (std::size_t i = 0; i < before.size(); ++i) {
    before.x[i] -= dt * before.vx[i];
    before.y[i] -= dt * before.vy[i];
    before.z[i] -= dt * before.vz[i];
  }
  NeighbourList list(m.cutoff(), {list_.settings().skin, 0});
  list.build(before, box_);
  const double estimate = estimate_stability(before, box_, m, list).dt_mechanics;
  const double moved = dt * store_.velocity(fastest).norm();
  throw UnstableError(step_ + 1, NonFinite{fastest, store_.id[fastest], "displacement", moved / r_o}, dt, estimate);
}

void Simulation::check_heat_step() const {
  // A substep h above dt_heat_diverges grows every field, by |1 - h lambda_max|
  // > 1 per substep. Between dt_heat and that bound it may hold (dt_heat comes
  // from an upper bound on lambda_max), so it runs. Checked once: the bound
  // moves with the geometry only, and auto substeps sit at 0.9 dt_heat.
  const StabilityEstimate e = stability();
  const double h = integrator_.dt / integrator_.heat_substeps;
  if (!(h > e.dt_heat_diverges)) return;
  throw std::invalid_argument(
      fmt::format("integrator: the heat substep dt / S = {:.4g} / {} diverges: it is {:.3g} times 2 / (the largest "
                  "c_i sum_j a_ij) = {:.4g}, above which every explicit heat step grows (stability estimate {:.4g}); "
                  "use [heat] substeps = \"auto\" ({} here) or lower dt",
                  integrator_.dt, integrator_.heat_substeps, h / e.dt_heat_diverges, e.dt_heat_diverges, e.dt_heat,
                  e.heat_substeps_for(integrator_.dt)));
}

void Simulation::check_separations() const {
  // The m-n repulsion grows as r^-n: at 1e-6 r_o a pair's force is finite but
  // about 1e24 e_o / r_o, and at r = 0 it is undefined, so such a start would
  // blow up in its first step. Refuse it here, naming the pair.
  const double r_o = kernel_.model().material.r_o;
  const double limit2 = kMinStartSeparation * kMinStartSeparation * r_o * r_o;
  for (std::size_t i = 0; i < store_.size(); ++i) {
    for (std::uint32_t k = 0; k < list_.count(i); ++k) {
      const std::uint32_t j = list_.neighbour(i, k);
      const double r2 = box_.minimum_image(store_.position(j) - store_.position(i)).squaredNorm();
      if (j > i && r2 < limit2) {
        throw std::invalid_argument("particles id " + std::to_string(store_.id[i]) + " and id " +
                                    std::to_string(store_.id[j]) + " start " + std::to_string(std::sqrt(r2)) +
                                    " apart, closer than " + std::to_string(kMinStartSeparation) +
                                    " r_o: the pair force is singular there; separate or remove them");
      }
    }
  }
}

void Simulation::check_finite() const {
  if (const auto bad = first_non_finite(store_)) throw NonFiniteError(step_, *bad);
}

Energies Simulation::energies() {
  KernelFeatures f = features_;
  f.force = true;
  f.energy = true;
  f.heat = false;  // psi still sets the depth: thermoelastic stays as the run has it
  const AlignedBuffer<double> fx = store_.fx, fy = store_.fy, fz = store_.fz, n_nb = store_.n_neighbours;
  evaluate(canonical(f));
  store_.fx = fx, store_.fy = fy, store_.fz = fz;
  store_.n_neighbours = n_nb;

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
  StabilityEstimate e;
  if (path_ == Path::parallel) {
    e = estimate_stability(store_, box_, kernel_.model(), list_);
  } else {
    NeighbourList list(kernel_.model().cutoff(), {list_.settings().skin, 0});
    ParticleStore copy = store_;
    list.build(copy, box_);
    e = estimate_stability(copy, box_, kernel_.model(), list);
  }
  // A contact conductance G adds G / (sigma m) to a touching particle's rate:
  // bound it over all particles, which may all touch some time.
  double g_max = environment_.heat.dissipation;
  for (const CollisionObject& o : environment_.objects) {
    if (o.heat) g_max = std::max(g_max, o.heat->conductance + environment_.heat.dissipation);
  }
  if (g_max > 0.0 && !store_.empty()) {
    double c_max = 0.0;
    for (std::size_t i = 0; i < store_.size(); ++i) {
      const double sigma = store_.has_specific_heat() ? store_.specific_heat[i] : model().material.specific_heat;
      c_max = std::max(c_max, 1.0 / (sigma * store_.mass[i]));
    }
    e.dt_heat = 2.0 / (2.0 / e.dt_heat + g_max * c_max);
  }
  return e;
}

}  // namespace molten
