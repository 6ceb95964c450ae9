#include "runner.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <csignal>
#include <limits>
#include <memory>

#include "analysis/bonds.hpp"
#include "analysis/structure_factor.hpp"
#include "frame.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_table.hpp"
#include "io/lammps_data.hpp"
#include "io/vtk.hpp"
#include "io/xyz.hpp"
#include "render/png_writer.hpp"
#include "render/renderer.hpp"
#include "scene/presets.hpp"
#include "scene/scene_builder.hpp"

namespace molten {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Temperatures {
  double mean = 0.0, max = 0.0;
};

Temperatures temperatures(const FrameView& f) {
  Temperatures t;
  const std::size_t n = f.store.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double theta = f.temperature(i);
    t.mean += theta;
    t.max = i == 0 ? theta : std::max(t.max, theta);
  }
  if (n > 0) t.mean /= static_cast<double>(n);
  return t;
}

// The thermo table's columns (docs/scene-format.md, "Outputs").
const std::vector<std::string> kThermoColumns = {
    "step",   "time",  "kinetic", "potential", "total", "sum_psi", "heat_in",       "heat_out",   "imbalance",
    "T_mean", "T_max", "n_mean",  "n_min",     "n_max", "wall_s",  "crystallinity", "bonds_mean"};

// Bonds of the run's start for the local order. They are taken from the
// scene's freshly built particles, also when resuming, so a resumed run's
// frames and thermo rows are bitwise those of the uninterrupted run.
constexpr double kBondRadius = 1.2;  // in r_o: the first shell and its thermal spread

class Outputs {
 public:
  Outputs(const scene::Scene& scene, const Simulation& sim, double psi0, bool resumed)
      : scene_(scene), dir_(scene.outputs.dir), psi0_(psi0) {
    fs::create_directories(dir_);
    if (scene.outputs.frames_every > 0) fs::create_directories(dir_ / "frames");
    fs::create_directories(dir_ / "checkpoints");
    if (scene.outputs.thermo_every > 0) {
      const std::string name =
          resumed ? fmt::format("thermo-from-{:09d}.csv", sim.step_count()) : std::string("thermo.csv");
      thermo_ = std::make_unique<io::CsvTable>(dir_ / name, kThermoColumns);
    }
    const double r_o = scene.model.material.r_o;
    const scene::Built initial = scene::build_particles(scene);
    bonds_ = analysis::bonds_within(initial.store, initial.box, kBondRadius * r_o);
    const scene::Body& first = scene.bodies.front();
    lattice_ = first.shape == scene::BodyShape::data ? std::nullopt : std::optional<LatticeKind>(first.lattice);
    settings_.width = scene.outputs.camera.width;
    settings_.height = scene.outputs.camera.height;
    settings_.t_min = scene.outputs.camera.t_min;
    settings_.t_max = scene.outputs.camera.t_max;
    settings_.particle_radius = scene.environment.particle_radius;
    const scene::Camera& c = scene.outputs.camera;
    if (c.automatic) {
      settings_.camera = render::default_camera(frame(sim), settings_);  // fixed for the whole film
    } else {
      settings_.camera = render::Camera{c.position, c.look_at, c.up, c.fov_degrees};
    }
  }

  FrameView frame(const Simulation& sim) const {
    return FrameView{sim.store(), sim.box(), sim.step_count(), sim.time(), scene_.model.material.specific_heat, {}};
  }

  std::vector<double> bond_fraction(const Simulation& sim) const {
    return analysis::bond_fraction(bonds_, sim.store(), sim.box(), kBondRadius * scene_.model.material.r_o);
  }

  void thermo(Simulation& sim, double wall) {
    if (!thermo_) return;
    const Energies e = sim.energies();
    const FrameView f = frame(sim);
    const Temperatures t = temperatures(f);
    const ParticleStore& s = sim.store();
    double n_sum = 0.0, n_min = s.empty() ? 0.0 : s.n_neighbours[0], n_max = n_min;
    for (double v : s.n_neighbours) {
      n_sum += v;
      n_min = std::min(n_min, v);
      n_max = std::max(n_max, v);
    }
    const HeatLedger& ledger = sim.ledger();
    const double imbalance = e.thermal - psi0_ - ledger.total();
    // Crystallinity of the first body's lattice (NaN for a data body): it reads
    // low once the body rotates, while the bond fraction does not.
    const double crystal = lattice_ ? analysis::crystallinity(s, *lattice_, scene_.model.material.r_o)
                                    : std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> bonds = bond_fraction(sim);
    double bonds_sum = 0.0;
    for (double b : bonds) bonds_sum += b;
    const double count = s.empty() ? 1.0 : static_cast<double>(s.size());
    thermo_->append({static_cast<double>(sim.step_count()), sim.time(), e.kinetic, e.potential, e.mechanical(),
                     e.thermal, ledger.entered(), ledger.left(), imbalance, t.mean, t.max, n_sum / count, n_min,
                     n_max, wall, crystal, bonds_sum / count});
  }

  void frames(const Simulation& sim) {
    const std::vector<double> bonds = bond_fraction(sim);
    FrameView f = frame(sim);
    f.bond_fraction = bonds;
    const fs::path stem = dir_ / "frames" / fmt::format("frame-{:09d}", sim.step_count());
    if (scene_.outputs.xyz) io::write_xyz(fs::path(stem).replace_extension(".xyz"), f);
    if (scene_.outputs.vtk) io::write_vtk(fs::path(stem).replace_extension(".vtk"), f);
    if (scene_.outputs.lammps) io::write_lammps_data(fs::path(stem).replace_extension(".data"), f);
    if (scene_.outputs.png) render::write_png(fs::path(stem).replace_extension(".png"), render::render(f, settings_));
  }

  fs::path checkpoint(const Simulation& sim) {
    const fs::path path = dir_ / "checkpoints" / fmt::format("step-{:09d}.ckpt", sim.step_count());
    io::write_checkpoint(path, {scene_.name, sim.integrator().dt, sim.state()});
    return path;
  }

  [[nodiscard]] const fs::path& dir() const { return dir_; }

 private:
  const scene::Scene& scene_;
  fs::path dir_;
  double psi0_;
  std::unique_ptr<io::CsvTable> thermo_;
  std::vector<analysis::Bond> bonds_;
  std::optional<LatticeKind> lattice_;
  render::RenderSettings settings_;
};

class Progress {
 public:
  Progress(std::FILE* log, bool enabled, long first, long last)
      : log_(log), enabled_(enabled), tty_(::isatty(::fileno(log)) != 0), first_(first), last_(last) {}

  void update(const Simulation& sim, const FrameView& f, bool force = false) {
    if (!enabled_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - shown_).count();
    if (!force && since < (tty_ ? 0.2 : 10.0)) return;
    shown_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const long done = sim.step_count() - first_, total = std::max(1L, last_ - first_);
    const double rate = elapsed > 0.0 ? static_cast<double>(done) * static_cast<double>(sim.store().size()) / elapsed : 0.0;
    const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
    const Temperatures t = temperatures(f);
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const std::string line = fmt::format("step {}/{}  t = {:.4g}  {:.3g} particle-steps/s  ETA {:.0f} s  T mean {:.4g} max {:.4g}",
                                         sim.step_count(), last_, sim.time(), rate, eta, t.mean, t.max);
    if (tty_) {
      const int width = 24, filled = static_cast<int>(fraction * width);
      fmt::print(log_, "\r[{}{}] {:3.0f}%  {}\033[K", std::string(static_cast<std::size_t>(filled), '#'),
                 std::string(static_cast<std::size_t>(width - filled), '-'), 100.0 * fraction, line);
    } else {
      fmt::print(log_, "{}\n", line);
    }
    std::fflush(log_);
  }
  void finish() {
    if (enabled_ && tty_) fmt::print(log_, "\n");
  }

 private:
  std::FILE* log_;
  bool enabled_, tty_;
  long first_, last_;
  Clock::time_point start_ = Clock::now(), shown_ = Clock::now();
};

Simulation start(const scene::Scene& scene, const RunOptions& options) {
  if (!options.resume) return scene::build_simulation(scene);
  io::Checkpoint cp = io::read_checkpoint(*options.resume);
  const scene::Built built = scene::build_particles(scene);
  // Before anything indexes by material or builds lists from the saved state.
  io::validate_against(cp, scene, built.store, *options.resume);
  IntegratorSettings integrator = scene.integrator;
  if (scene.auto_heat_substeps) {
    integrator.heat_substeps = scene::build_simulation(scene).stability().heat_substeps_for(integrator.dt);
  }
  return Simulation::resume(std::move(cp.state), built.box, scene.model, integrator, scene.neighbours, scene.path,
                            scene.environment);
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return fmt::format("signal {}", sig);
  }
}

}  // namespace

void apply_overrides(scene::Scene& scene, const RunOptions& o) {
  if (o.steps) scene.steps = *o.steps;
  if (o.duration) {
    const double steps = std::round(*o.duration / scene.integrator.dt);
    // lround() of a value beyond long's range is undefined; a run that long is a typo anyway.
    if (!(steps <= static_cast<double>(std::numeric_limits<long>::max() / 2))) {
      throw std::invalid_argument(fmt::format("--time {} is {:.3g} steps of dt = {}: more than a run can count",
                                              *o.duration, steps, scene.integrator.dt));
    }
    scene.steps = static_cast<long>(steps);
  }
  if (o.out_dir) scene.outputs.dir = *o.out_dir;
  if (o.thermo_every) scene.outputs.thermo_every = *o.thermo_every;
  if (o.frames_every) scene.outputs.frames_every = *o.frames_every;
  if (o.checkpoint_every) scene.outputs.checkpoint_every = *o.checkpoint_every;
  if (o.path) scene.path = *o.path;
  if (o.preset) scene.preset = *o.preset;
  if (o.precision) {
    if (*o.precision == Precision::mixed && !mixed_precision_covers(scene.model)) {
      throw std::invalid_argument(std::string("--precision mixed: ") + kMixedPrecisionCovers + "; scene " +
                                  scene.file + " needs double");
    }
    scene.integrator.precision = *o.precision;
  }
}

RunResult run_scene(const scene::Scene& input, const RunOptions& options, std::FILE* log) {
  if (options.memory_limit) check_memory(input, estimate_memory(input), *options.memory_limit);
  // A preset's dt comes from the built particles, so after the memory check;
  // the command line's step counts then count steps of that dt.
  scene::Scene scene = scene::resolved(input);
  if (input.preset) {
    apply_overrides(scene, options);
    scene.preset.reset();
    const scene::Numerics n = scene::numerics_of(*input.preset);
    fmt::print(log, "molten: preset {}: dt = {} x the stability estimate = {:.4g}, {} precision, heat substeps auto\n",
               scene::to_string(*input.preset), n.dt_fraction, scene.integrator.dt,
               scene.integrator.precision == Precision::mixed ? "mixed" : "double");
  }
  Simulation sim = start(scene, options);
  const double psi0 = options.resume ? sim.energies().thermal - sim.ledger().total() : sim.energies().thermal;
  Outputs out(scene, sim, psi0, options.resume.has_value());
  const StabilityEstimate est = sim.stability();
  fmt::print(log, "molten: scene \"{}\" ({}), {} particles, {} path, dt = {} (limits: mechanics {:.4g}, heat {:.4g}, "
                  "heat substeps {})\n",
             scene.name, scene.file, sim.store().size(), to_string(sim.path()), scene.integrator.dt,
             est.dt_mechanics, est.dt_heat, sim.integrator().heat_substeps);
  if (scene.integrator.dt > est.dt_mechanics && scene.integrator.mechanics) {
    fmt::print(log, "molten: warning: dt exceeds the mechanical stability estimate {:.4g}\n", est.dt_mechanics);
  }
  fmt::print(log, "molten: writing to {}/\n", out.dir().string());

  const auto started = Clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };
  const long last = options.resume ? std::max(scene.steps, sim.step_count()) : scene.steps;
  Progress progress(log, options.progress, sim.step_count(), last);
  const auto every = [&](long k) { return k > 0 && sim.step_count() % k == 0; };
  const auto stop_signal = [&] { return options.stop ? options.stop->load(std::memory_order_relaxed) : 0; };
  const scene::Outputs& o = scene.outputs;
  if (!options.resume) {
    if (o.thermo_every > 0) out.thermo(sim, 0.0);
    if (o.frames_every > 0) out.frames(sim);
  }
  try {
    // The flag is read between steps only: a step is never left half done.
    while (sim.step_count() < last && stop_signal() == 0) {
      sim.step();
      if (every(o.thermo_every)) out.thermo(sim, wall());
      if (every(o.frames_every)) out.frames(sim);
      if (every(o.checkpoint_every)) out.checkpoint(sim);
      progress.update(sim, out.frame(sim));
    }
  } catch (const NonFiniteError&) {
    progress.finish();
    throw;  // the last periodic checkpoint is the last good state; nothing non-finite is written
  }
  RunResult result;
  result.step = sim.step_count();
  result.stopped_by = sim.step_count() < last ? stop_signal() : 0;
  // Stopped early: the thermo table ends at the step the checkpoint holds, so
  // a resumed run's table (thermo-from-<step>.csv) continues it without a gap.
  if (result.stopped_by != 0 && o.thermo_every > 0 && !every(o.thermo_every)) out.thermo(sim, wall());
  progress.update(sim, out.frame(sim), true);
  progress.finish();
  result.checkpoint = out.checkpoint(sim);
  if (result.stopped_by != 0) {
    fmt::print(log, "molten: stopped by {} at step {} of {}; checkpoint {}; continue with --resume {}\n",
               signal_name(result.stopped_by), sim.step_count(), last, result.checkpoint.string(),
               result.checkpoint.string());
  } else {
    fmt::print(log, "molten: done, {} steps in {:.3g} s; final checkpoint {}\n", sim.step_count(), wall(),
               result.checkpoint.string());
  }
  return result;
}

}  // namespace molten
