// The speed-accuracy study of docs/tradeoff.md: reference scenes run over a
// grid of numerical knobs, each point's cost and its error against a converged
// run (dt = 0.025 of the stability estimate, 0.05 for beam_melt, double
// precision, velocity Verlet).
//
//   molten_tradeoff SCENES_DIR [--quick] > tradeoff.csv
//
// Cases (all points of a case run in this one process, one after another):
//   beam_melt  scenes/beam_melt.toml, 300 tau: position and temperature error at
//              t = 25, 100, 300, crystallinity curve deviation (every 10 tau), the
//              time the beam loses its shape (crystallinity below half its start);
//   heat_bar   scenes/heat_bar.toml (heat only), 40 tau: temperature error at t = 10, 40;
//   nve_block  a periodic FCC block of 500 particles, r_b = 1.3 (first shell), psi = 2,
//              no heat flow, started 0.05 r_o off its sites so that it rings, 100 tau:
//              energy drift per particle per unit time (slope of a least-squares
//              line) and the largest deviation.
// Each point's dt is the fraction of the estimate rounded down to divide the
// sample spacing, so every run samples at the same times.
// Knobs: dt fraction, precision, integrator, heat substeps (auto or 1), skin,
// weight (nve_block only: cubic or a sharp cutoff, a change of model, not of numerics).
// --quick: beam_melt at 30 tau and fewer points, to check the program runs.
// Progress goes to stderr; the CSV to stdout.

#include <fmt/core.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/analysis/structure_factor.hpp"
#include "core/lattice.hpp"
#include "core/random.hpp"
#include "core/scene/presets.hpp"
#include "core/scene/scene_builder.hpp"
#include "core/scene/scene_reader.hpp"

namespace {

using namespace molten;
using Clock = std::chrono::steady_clock;

struct Knobs {
  double dt_fraction = 0.2;
  Precision precision = Precision::fp64;
  Scheme scheme = Scheme::velocity_verlet;
  bool auto_substeps = true;
  double skin = 0.3;
  WeightKind weight = WeightKind::cubic;
};

std::string describe(const Knobs& k) {
  return fmt::format("{},{},{},{},{},{}", k.dt_fraction, k.precision == Precision::mixed ? "mixed" : "double",
                     k.scheme == Scheme::velocity_verlet ? "verlet" : "euler", k.auto_substeps ? "auto" : "1", k.skin,
                     k.weight == WeightKind::cubic ? "cubic" : "none");
}

// What a run records at its sample times.
struct Sample {
  double time = 0.0;
  Box box;  // for minimum-image differences in periodic boxes
  std::unordered_map<ParticleId, Vec3> position;
  std::unordered_map<ParticleId, double> temperature;
  double crystallinity = 0.0;
  double energy = 0.0;  // E_K + E_P (+ sum psi, constant without heat flow)
};

struct Run {
  Knobs knobs;
  double dt = 0.0;
  long steps = 0;
  double wall = 0.0;  // seconds in Simulation::step, samples excluded
  std::size_t particles = 0;
  std::vector<Sample> samples;
  std::string failure;  // non-empty: the run stopped (blow-up, validity)
};

struct Case {
  std::string name;
  scene::Scene scene;
  std::vector<double> sample_times;
  bool crystallinity = false;
  bool energy = false;
  double converged_fraction = 0.025;
};

Sample sample(Simulation& sim, const Case& c) {
  Sample s;
  s.time = sim.time();
  s.box = sim.box();
  const ParticleStore& st = sim.store();
  for (std::size_t i = 0; i < st.size(); ++i) {
    s.position[st.id[i]] = st.position(i);
    s.temperature[st.id[i]] = st.psi[i] / (sim.model().material.specific_heat * st.mass[i]);
  }
  if (c.crystallinity) s.crystallinity = analysis::crystallinity(st, LatticeKind::fcc, sim.model().material.r_o);
  if (c.energy) {
    const Energies e = sim.energies();
    s.energy = e.mechanical() + e.thermal;
  }
  return s;
}

Run run(const Case& c, const Knobs& k) {
  scene::Scene s = c.scene;
  s.model.material.weight = k.weight;
  if (k.weight == WeightKind::none) s.model.material.r_c = s.model.material.r_b;
  s.neighbours.skin = k.skin;
  s.integrator.scheme = k.scheme;
  scene::apply_numerics(s, {k.dt_fraction, k.precision, k.auto_substeps});
  const double spacing = c.sample_times[1] - c.sample_times[0];
  s.integrator.dt = spacing / std::ceil(spacing / s.integrator.dt);
  Run r;
  r.knobs = k;
  r.dt = s.integrator.dt;
  Simulation sim = scene::build_simulation(s);
  r.particles = sim.store().size();
  std::size_t next = 0;
  try {
    while (next < c.sample_times.size()) {
      // The sample belongs to the step nearest its time.
      const long target = std::lround(c.sample_times[next] / r.dt);
      const auto t0 = Clock::now();
      while (sim.step_count() < target) sim.step();
      r.wall += std::chrono::duration<double>(Clock::now() - t0).count();
      r.samples.push_back(sample(sim, c));
      ++next;
    }
  } catch (const std::exception& e) {
    r.failure = e.what();
  }
  r.steps = sim.step_count();
  fmt::print(stderr, "  {:10s} {:36s} dt {:.4g}: {} steps in {:.1f} s{}\n", c.name, describe(k), r.dt, r.steps, r.wall,
             r.failure.empty() ? "" : " (stopped: " + r.failure.substr(0, 80) + ")");
  return r;
}

double rms_position(const Sample& a, const Sample& b) {
  double sum = 0.0;
  for (const auto& [id, x] : a.position) sum += a.box.minimum_image(x - b.position.at(id)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(a.position.size()));
}
double rms_temperature(const Sample& a, const Sample& b) {
  double sum = 0.0;
  for (const auto& [id, t] : a.temperature) sum += (t - b.temperature.at(id)) * (t - b.temperature.at(id));
  return std::sqrt(sum / static_cast<double>(a.temperature.size()));
}

// The first sample time at which crystallinity is below half its initial value (NaN: never).
double shape_loss_time(const Run& r) {
  if (r.samples.empty()) return NAN;
  const double start = r.samples.front().crystallinity;
  for (const Sample& s : r.samples) {
    if (s.crystallinity < 0.5 * start) return s.time;
  }
  return NAN;
}

// Slope of E(t) by least squares, and the largest |E(t) - E(0)|, per particle.
std::pair<double, double> energy_drift(const Run& r) {
  if (r.samples.size() < 2) return {NAN, NAN};
  const double n = static_cast<double>(r.samples.size());
  double st = 0, se = 0, stt = 0, ste = 0, largest = 0;
  for (const Sample& s : r.samples) {
    st += s.time, se += s.energy, stt += s.time * s.time, ste += s.time * s.energy;
    largest = std::max(largest, std::abs(s.energy - r.samples.front().energy));
  }
  const double slope = (n * ste - st * se) / (n * stt - st * st);
  const double per = 1.0 / static_cast<double>(r.particles);
  return {std::abs(slope) * per, largest * per};
}

// The error columns of a run against the converged one, at the given sample indices.
void print_row(const Case& c, const Run& r, const Run& converged, const std::vector<std::size_t>& at) {
  const double steps_per_s = r.wall > 0.0 ? static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.wall : NAN;
  fmt::print("{},{},{:.6g},{},{:.4g},{:.4g}", c.name, describe(r.knobs), r.dt, r.steps, r.wall, steps_per_s);
  for (std::size_t k : at) {
    const bool have = r.failure.empty() && k < r.samples.size();
    fmt::print(",{:.4g},{:.4g}", have ? rms_position(r.samples[k], converged.samples[k]) : NAN,
               have ? rms_temperature(r.samples[k], converged.samples[k]) : NAN);
  }
  double cryst = NAN, loss = NAN, drift = NAN, deviation = NAN;
  if (r.failure.empty()) {
    if (c.crystallinity) {
      cryst = 0.0;
      for (std::size_t k = 0; k < r.samples.size(); ++k) {
        cryst = std::max(cryst, std::abs(r.samples[k].crystallinity - converged.samples[k].crystallinity));
      }
      loss = shape_loss_time(r) - shape_loss_time(converged);
    }
    if (c.energy) std::tie(drift, deviation) = energy_drift(r);
  }
  fmt::print(",{:.4g},{:.4g},{:.4g},{:.4g},{}\n", cryst, loss, drift, deviation, r.failure.empty() ? "ok" : "stopped");
  std::fflush(stdout);
}

scene::Scene nve_block() {
  scene::Scene s;
  s.name = "nve_block";
  s.file = "<nve_block>";
  scene::Body b;
  b.cells = {5, 5, 5};
  b.psi = 2.0;
  b.jitter = 0.05;
  s.bodies.push_back(b);
  const double side = 5.0 * std::sqrt(2.0);
  s.box = Box(Vec3::Zero(), Vec3::Constant(side), {true, true, true});
  s.model.material.r_b = 1.3;
  s.model.material.conductivity = 0.0;
  s.integrator.heat = false;
  s.environment.particle_radius = 0.5;
  s.steps = 0;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: molten_tradeoff SCENES_DIR [--quick] > tradeoff.csv\n");
    return 2;
  }
  const std::string dir = argv[1];
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  std::vector<Case> cases;
  {
    Case beam{"beam_melt", scene::read_scene_file(dir + "/beam_melt.toml"), {}, true, false, 0.05};
    const double end = quick ? 30.0 : 300.0;
    for (double t = 0.0; t <= end + 1e-9; t += 10.0) beam.sample_times.push_back(t);
    cases.push_back(beam);
    cases.push_back({"heat_bar", scene::read_scene_file(dir + "/heat_bar.toml"), {0.0, 10.0, 40.0}, false, false});
    Case nve{"nve_block", nve_block(), {}, false, true};
    for (double t = 0.0; t <= (quick ? 10.0 : 100.0) + 1e-9; t += 1.0) nve.sample_times.push_back(t);
    cases.push_back(nve);
  }

  fmt::print("case,dt_fraction,precision,integrator,heat_substeps,skin,weight,dt,steps,wall_s,particle_steps_per_s,"
             "pos_err_a,temp_err_a,pos_err_b,temp_err_b,pos_err_c,temp_err_c,crystallinity_dev,shape_loss_shift,"
             "energy_drift,energy_deviation,status\n");
  fmt::print(stderr, "molten_tradeoff: {} threads\n", omp_get_max_threads());
  for (const Case& c : cases) {
    std::vector<Knobs> grid;
    const std::vector<double> fractions = quick ? std::vector<double>{0.2, 0.4} : std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.6};
    for (double f : fractions) {
      for (Precision p : {Precision::fp64, Precision::mixed}) grid.push_back({f, p});
    }
    for (double f : {0.2, 0.4}) grid.push_back({f, Precision::fp64, Scheme::symplectic_euler});
    if (c.name == "heat_bar") {
      for (double f : {0.4, 0.6}) grid.push_back({f, Precision::fp64, Scheme::velocity_verlet, false});
    }
    if (c.name == "nve_block") {
      for (double skin : {0.1, 0.5}) grid.push_back({0.2, Precision::fp64, Scheme::velocity_verlet, true, skin});
      grid.push_back({0.2, Precision::fp64, Scheme::velocity_verlet, true, 0.3, WeightKind::none});
    }
    const Run converged = run(c, {c.converged_fraction});
    if (!converged.failure.empty()) {
      std::fprintf(stderr, "molten_tradeoff: the converged %s run failed: %s\n", c.name.c_str(), converged.failure.c_str());
      return 1;
    }
    // Error columns a, b, c: samples at these times.
    std::vector<std::size_t> at;
    const std::vector<double> times = c.name == "beam_melt"   ? (quick ? std::vector<double>{10, 20, 30} : std::vector<double>{20, 100, 300})
                                      : c.name == "heat_bar" ? std::vector<double>{10, 40, 40}
                                                             : std::vector<double>{10, 50, quick ? 10.0 : 100.0};
    for (double t : times) {
      std::size_t best = 0;
      for (std::size_t k = 0; k < c.sample_times.size(); ++k) {
        if (std::abs(c.sample_times[k] - t) < std::abs(c.sample_times[best] - t)) best = k;
      }
      at.push_back(best);
    }
    print_row(c, converged, converged, at);
    for (const Knobs& k : grid) print_row(c, run(c, k), converged, at);
  }
  return 0;
}
