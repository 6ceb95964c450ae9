// The whole step: molten::Simulation::step() on the parallel path, velocity
// Verlet, dt 0.005, heat on (the fused force + heat kernel each step), with the
// neighbour-list upkeep (displacement check every step, rebuild once a particle
// moved skin/2, spatial sort every 10th build) amortised over the steps timed.
//   step/verlet_heat  the step as scenes run it
//   step/verlet_heat_mixed  the same in mixed precision (Precision::mixed)
//   step/verlet       heat off (psi frozen, force-only kernel): the work LAMMPS does,
//                     for perf/lammps_side_by_side.sh; only with --molten_step_force
//   step_skin/skin:S  the skin study, only with --molten_skins: step/verlet_heat
//                     from the collapsed state (below) with list skin S
//
// The standard workload is not in equilibrium: with r_b = sqrt(3) r_o the FCC
// lattice collapses (docs/performance.md, "Whole step"), so the list grows and
// rebuilds become frequent after a few hundred steps. Each run therefore starts
// a fresh Simulation from the cached workload and times a fixed number of steps
// (Options::steps, default 200): every measurement covers the same steps 1..200,
// whatever the machine's speed. The counters report what those steps contained.
//
// The skin study times the state the standard workload reaches after the
// collapse, where the list rebuilds every few steps and the skin's trade
// (fewer rebuilds against more listed pairs) shows: the standard workload run
// --molten_skin_warmup steps (default 2000) at skin 0.2, once per size and
// cached, then each skin's Simulation from that state times --molten_steps.
// The warm-up's state does not depend on the thread count (results are
// bitwise thread-count independent).

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/simulation.hpp"
#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

IntegratorSettings standard_integrator(bool heat, Precision precision) {
  IntegratorSettings integrator;
  integrator.scheme = Scheme::velocity_verlet;
  integrator.dt = 0.005;
  integrator.heat = heat;
  integrator.precision = precision;
  return integrator;
}

// Times one step per iteration and reports what those steps contained.
void time_steps(benchmark::State& state, Simulation& sim) {
  const long builds_before = sim.neighbours().builds();
  for (auto _ : state) {
    sim.step();
    benchmark::ClobberMemory();
  }
  const double n = static_cast<double>(sim.store().size());
  const double steps = static_cast<double>(state.iterations());
  const double rebuilds = static_cast<double>(sim.neighbours().builds() - builds_before);
  state.counters["N"] = n;
  state.counters["particle_steps_per_s"] = per_second(n);
  state.counters["steps"] = steps;
  state.counters["rebuilds"] = rebuilds;
  state.counters["rebuilds_per_step"] = rebuilds / steps;
  state.counters["entries_per_particle_end"] = static_cast<double>(sim.neighbours().pair_entries()) / n;
  state.counters["bytes_per_particle"] = static_cast<double>(sim.store().bytes() + sim.neighbours().bytes()) / n;
}

void whole_step(benchmark::State& state, int cells, int threads, bool heat, Precision precision) {
  const ScopedThreads guard(threads);
  const Workload& w = standard_workload(cells);
  Simulation sim(w.store, w.box, w.model, standard_integrator(heat, precision), w.neighbours, Path::parallel);
  time_steps(state, sim);
}

// The standard workload's store after `warmup` steps, cached per (cells, warmup).
const ParticleStore& collapsed_state(int cells, long warmup, int threads) {
  static std::map<std::pair<int, long>, ParticleStore> cache;
  const auto key = std::make_pair(cells, warmup);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  const ScopedThreads guard(threads);
  const Workload& w = standard_workload(cells);
  Simulation sim(w.store, w.box, w.model, standard_integrator(true, Precision::fp64), w.neighbours, Path::parallel);
  std::fprintf(stderr, "molten_bench: skin study: %ld warm-up steps at N = %zu ...\n", warmup, w.size());
  sim.run(warmup);
  return cache.emplace(key, sim.store()).first->second;
}

void step_skin(benchmark::State& state, int cells, int threads, double skin, long warmup, int warmup_threads) {
  const ParticleStore& start = collapsed_state(cells, warmup, warmup_threads);
  const ScopedThreads guard(threads);
  const Workload& w = standard_workload(cells);
  NeighbourSettings neighbours = w.neighbours;
  neighbours.skin = skin;
  // A skin whose list range passes half the box (a small size) is refused
  // here, for this benchmark only.
  std::optional<Simulation> sim;
  try {
    sim.emplace(start, w.box, w.model, standard_integrator(true, Precision::fp64), neighbours, Path::parallel);
  } catch (const std::invalid_argument& e) {
    state.SkipWithError(e.what());
    return;
  }
  time_steps(state, *sim);
  state.counters["skin"] = skin;
}

}  // namespace

void register_step_benchmarks(const Options& options) {
  for (const int cells : options.sizes) {
    if (cells >= kCells2M && !options.step_2m) continue;
    for (const bool heat : {true, false}) {
      if (!heat && !options.step_force) continue;
      for (const Precision precision : {Precision::fp64, Precision::mixed}) {
        if (precision == Precision::mixed && !heat) continue;
        for (const int threads : options.threads) {
          const std::string kind = !heat ? "step/verlet/" : precision == Precision::mixed ? "step/verlet_heat_mixed/"
                                                                                          : "step/verlet_heat/";
          const std::string name = kind + size_tag(cells) + "/" + thread_tag(threads);
          auto* b = benchmark::RegisterBenchmark(name.c_str(), whole_step, cells, threads, heat, precision);
          configure(b, options, 0.0);
          b->Iterations(options.steps);
        }
      }
    }
    for (const double skin : options.skins) {
      for (const int threads : options.threads) {
        const std::string name = "step_skin/" + skin_tag(skin) + "/" + size_tag(cells) + "/" + thread_tag(threads);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), step_skin, cells, threads, skin, options.skin_warmup,
                                               options.max_threads);
        configure(b, options, 0.0);
        b->Iterations(options.steps);
      }
    }
  }
}

}  // namespace molten::perf
