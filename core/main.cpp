// molten: the command-line program.
//
// Exit codes: 0 success; 1 `validate` found deviations beyond its tolerance;
// 2 bad command line or invalid scene; 3 a run failed (input/output, a
// damaged checkpoint, ...); 4 the run produced a non-finite value or, under
// the `error` validity policy, psi at or above h e_o; 5 a run stopped by
// SIGINT or SIGTERM after checkpointing its last complete step.

#include <omp.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <optional>

#include "builtin_scenes.hpp"
#include "info.hpp"
#include "io/parse_error.hpp"
#include "memory_estimate.hpp"
#include "runner.hpp"
#include "scene/presets.hpp"
#include "scene/scene_reader.hpp"
#include "validate.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviation = 1;
constexpr int kExitUsage = 2;
constexpr int kExitRuntime = 3;
constexpr int kExitNonFinite = 4;
constexpr int kExitInterrupted = 5;

// Only lock-free atomics may be touched from a signal handler.
std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) { stop_signal.store(sig, std::memory_order_relaxed); }

// SIGINT and SIGTERM ask a run to stop after its current step. The handler is
// reset once it ran, so a second signal ends the program at once. A signal the
// parent set to be ignored (nohup, a background job of a script) stays ignored.
void catch_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    if (sigaction(sig, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    sigaction(sig, &action, nullptr);
  }
}

// CLI11's own NonNegativeNumber and PositiveNumber print DBL_MAX in full; these
// say what is expected, in the words of the scene diagnostics.
CLI::Validator number_check(const std::string& expected, bool (*accept)(double)) {
  return CLI::Validator(
      [expected, accept](std::string& text) {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "expected " + expected + ", found '" + text + "'";
        if (!accept(value)) return "value " + text + " is out of range (expected " + expected + ")";
        return std::string();
      },
      expected);
}
const CLI::Validator kNonNegative = number_check("a number >= 0", [](double v) { return v >= 0.0; });
const CLI::Validator kPositive = number_check("a finite number > 0", [](double v) { return v > 0.0 && std::isfinite(v); });

// Accepts what parse_memory_size() does; CLI11 reports its message as a usage error.
const CLI::Validator kMemorySize(
    [](std::string& text) {
      try {
        molten::parse_memory_size(text);
        return std::string();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
    },
    "SIZE", "memory size");

// The --memory-limit value, or else what the machine has available.
std::optional<molten::MemoryLimit> memory_limit(const std::string& option) {
  if (!option.empty()) return molten::MemoryLimit{molten::parse_memory_size(option), "--memory-limit " + option};
  return molten::available_memory();
}

molten::scene::Scene load(const std::string& path, int scale) {
  molten::scene::Scene s = path.empty() ? molten::scene::read_scene_text(molten::builtin_beam_melt(), "<built-in beam_melt>")
                                        : molten::scene::read_scene_file(path);
  if (scale != 1) molten::scene::scale_scene(s, scale);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"molten: thermal particles that soften, melt, flow and freeze"};
  app.require_subcommand(1);
  // Subcommands pass the options they do not know to the program, so
  // `molten run SCENE --threads 4` works as well as `molten --threads 4 run SCENE`.
  app.fallthrough();
  int threads = 0;
  // The upper bound keeps a typo from asking the OpenMP runtime for a million threads.
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
  std::string memory_option;
  const std::string memory_help = "refuse a scene whose memory estimate exceeds this, e.g. 8G, 500M "
                                  "(default: the memory available)";

  std::string scene_path;
  int scale = 1;
  molten::RunOptions run_options;
  std::string path_name;
  std::string precision_name;
  std::string preset_name;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "run a scene (default: the built-in beam_melt) and write its outputs");
  run->add_option("scene", scene_path, "scene file (TOML); none: the built-in beam_melt");
  auto* steps = run->add_option("--steps", run_options.steps, "number of steps (overrides the scene)")
                    ->check(kNonNegative);
  run->add_option("--time", run_options.duration, "simulated time to run (overrides the scene)")
      ->check(kPositive)
      ->excludes(steps);
  run->add_option("--out", run_options.out_dir, "output folder (overrides the scene)");
  run->add_option("--thermo-every", run_options.thermo_every, "steps between thermo rows (0: none)")
      ->check(kNonNegative);
  run->add_option("--frames-every", run_options.frames_every, "steps between frames (0: none)")
      ->check(kNonNegative);
  run->add_option("--checkpoint-every", run_options.checkpoint_every, "steps between checkpoints (0: final only)")
      ->check(kNonNegative);
  run->add_option("--resume", run_options.resume, "continue from this checkpoint")->check(CLI::ExistingFile);
  run->add_option("--path", path_name, "parallel or reference")->check(CLI::IsMember({"parallel", "reference"}));
  run->add_option("--precision", precision_name, "double, or mixed (float pair arithmetic, double sums)")
      ->check(CLI::IsMember({"double", "mixed"}));
  run->add_option("--preset", preset_name,
                  "draft, balanced or accurate: dt, precision and heat substeps by measured error and cost "
                  "(docs/tradeoff.md)")
      ->check(CLI::IsMember({"draft", "balanced", "accurate"}));
  run->add_option("--scale", scale, "multiply the scene's size (lengths and cells) by this whole number")
      ->check(CLI::Range(1, 1000));
  run->add_flag("--quiet", quiet, "no progress display");
  run->add_option("--memory-limit", memory_option, memory_help)->check(kMemorySize);

  std::string info_path;
  CLI::App* info = app.add_subcommand("info", "particle count, memory, stable time steps and kernel features");
  info->add_option("scene", info_path, "scene file; none: the built-in beam_melt");
  info->add_option("--scale", scale, "multiply the scene's size by this whole number")->check(CLI::Range(1, 1000));
  info->add_option("--memory-limit", memory_option, memory_help)->check(kMemorySize);
  info->add_option("--preset", preset_name, "draft, balanced or accurate (as for run)")
      ->check(CLI::IsMember({"draft", "balanced", "accurate"}));

  std::string validate_path;
  molten::ValidateOptions validate_options;
  CLI::App* validate = app.add_subcommand("validate", "run a scene through the reference and parallel paths side by side");
  validate->add_option("scene", validate_path, "scene file; none: the built-in beam_melt");
  validate->add_option("--steps", validate_options.steps, "steps to compare")->check(kPositive);
  validate->add_option("--tolerance", validate_options.tolerance, "largest allowed deviation")
      ->check(kPositive);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (threads > 0) omp_set_num_threads(threads);
  if (!path_name.empty()) run_options.path = path_name == "reference" ? molten::Path::reference : molten::Path::parallel;
  if (!preset_name.empty()) run_options.preset = molten::scene::preset_named(preset_name);
  if (!precision_name.empty()) {
    run_options.precision = precision_name == "mixed" ? molten::Precision::mixed : molten::Precision::fp64;
  }
  run_options.progress = !quiet;

  try {
    if (*run) {
      molten::scene::Scene s = load(scene_path, scale);
      molten::apply_overrides(s, run_options);
      run_options.memory_limit = memory_limit(memory_option);
      run_options.stop = &stop_signal;
      catch_stop_signals();
      if (molten::run_scene(s, run_options, stdout).stopped_by != 0) return kExitInterrupted;
    } else if (*info) {
      molten::scene::Scene s = load(info_path, scale);
      if (run_options.preset) s.preset = run_options.preset;
      const std::optional<molten::MemoryLimit> limit = memory_limit(memory_option);
      if (limit) molten::check_memory(s, molten::estimate_memory(s), *limit);
      molten::print_scene_info(s, stdout);
    } else if (*validate) {
      return molten::validate_scene(load(validate_path, 1), validate_options, stdout) ? kExitOk : kExitDeviation;
    }
  } catch (const molten::scene::SceneError& e) {
    std::fprintf(stderr, "%s\nmolten: the scene is invalid; nothing was run or written\n", e.what());
    return kExitUsage;
  } catch (const molten::MemoryLimitError& e) {
    std::fprintf(stderr, "molten: %s\nmolten: nothing was run or written\n", e.what());
    return kExitUsage;
  } catch (const molten::ValidityError& e) {
    std::fprintf(stderr, "molten: %s\n", e.what());
    return kExitNonFinite;
  } catch (const molten::NonFiniteError& e) {
    std::fprintf(stderr, "molten: %s\nmolten: stopped; the last periodic checkpoint holds the last good state\n",
                 e.what());
    return kExitNonFinite;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "molten: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "molten: %s\n", e.what());
    return kExitRuntime;
  }
  return kExitOk;
}
