// The whole step: molten::Simulation::step() on the parallel path, velocity
// Verlet, dt 0.005, heat on (the fused force + heat kernel each step), with the
// neighbour-list upkeep (displacement check every step, rebuild once a particle
// moved skin/2, spatial sort every 10th build) amortised over the steps timed.
//   step/verlet_heat  the step as scenes run it
//   step/verlet_heat_mixed  the same in mixed precision (Precision::mixed)
//   step/verlet       heat off (psi frozen, force-only kernel): the work LAMMPS does,
//                     for perf/lammps_side_by_side.sh; only with --molten_step_force
//
// The standard workload is not in equilibrium: with r_b = sqrt(3) r_o the FCC
// lattice collapses (docs/performance.md, "Whole step"), so the list grows and
// rebuilds become frequent after a few hundred steps. Each run therefore starts
// a fresh Simulation from the cached workload and times a fixed number of steps
// (Options::steps, default 200): every measurement covers the same steps 1..200,
// whatever the machine's speed. The counters report what those steps contained.

#include <benchmark/benchmark.h>

#include "core/simulation.hpp"
#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {
namespace {

void whole_step(benchmark::State& state, int cells, int threads, bool heat, Precision precision) {
  const ScopedThreads guard(threads);
  const Workload& w = standard_workload(cells);
  IntegratorSettings integrator;
  integrator.scheme = Scheme::velocity_verlet;
  integrator.dt = 0.005;
  integrator.heat = heat;
  integrator.precision = precision;
  Simulation sim(w.store, w.box, w.model, integrator, w.neighbours, Path::parallel);
  const long builds_before = sim.neighbours().builds();
  for (auto _ : state) {
    sim.step();
    benchmark::ClobberMemory();
  }
  const double n = w.particles();
  const double steps = static_cast<double>(state.iterations());
  state.counters["N"] = n;
  state.counters["particle_steps_per_s"] = per_second(n);
  state.counters["steps"] = steps;
  state.counters["rebuilds"] = static_cast<double>(sim.neighbours().builds() - builds_before);
  state.counters["entries_per_particle_end"] = static_cast<double>(sim.neighbours().pair_entries()) / n;
  state.counters["bytes_per_particle"] = static_cast<double>(sim.store().bytes() + sim.neighbours().bytes()) / n;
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
  }
}

}  // namespace molten::perf
