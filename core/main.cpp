// molten: the command-line program.
//
// Exit codes: 0 success; 1 `validate` found deviations beyond its tolerance;
// 2 bad command line or invalid scene; 3 a run failed (input/output, a
// damaged checkpoint, ...); 4 the run produced a non-finite value or, under
// the `error` validity policy, psi at or above h e_o.

#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "builtin_scenes.hpp"
#include "info.hpp"
#include "io/parse_error.hpp"
#include "runner.hpp"
#include "scene/scene_reader.hpp"
#include "validate.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDeviation = 1;
constexpr int kExitUsage = 2;
constexpr int kExitRuntime = 3;
constexpr int kExitNonFinite = 4;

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
  int threads = 0;
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);

  std::string scene_path;
  int scale = 1;
  molten::RunOptions run_options;
  std::string path_name;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "run a scene (default: the built-in beam_melt) and write its outputs");
  run->add_option("scene", scene_path, "scene file (TOML); none: the built-in beam_melt");
  auto* steps = run->add_option("--steps", run_options.steps, "number of steps (overrides the scene)")
                    ->check(CLI::NonNegativeNumber);
  run->add_option("--time", run_options.duration, "simulated time to run (overrides the scene)")
      ->check(CLI::PositiveNumber)
      ->excludes(steps);
  run->add_option("--out", run_options.out_dir, "output folder (overrides the scene)");
  run->add_option("--thermo-every", run_options.thermo_every, "steps between thermo rows (0: none)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--frames-every", run_options.frames_every, "steps between frames (0: none)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--checkpoint-every", run_options.checkpoint_every, "steps between checkpoints (0: final only)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--resume", run_options.resume, "continue from this checkpoint")->check(CLI::ExistingFile);
  run->add_option("--path", path_name, "parallel or reference")->check(CLI::IsMember({"parallel", "reference"}));
  run->add_option("--scale", scale, "multiply the scene's size (lengths and cells) by this whole number")
      ->check(CLI::Range(1, 1000));
  run->add_flag("--quiet", quiet, "no progress display");

  std::string info_path;
  CLI::App* info = app.add_subcommand("info", "particle count, memory, stable time steps and kernel features");
  info->add_option("scene", info_path, "scene file; none: the built-in beam_melt");
  info->add_option("--scale", scale, "multiply the scene's size by this whole number")->check(CLI::Range(1, 1000));

  std::string validate_path;
  molten::ValidateOptions validate_options;
  CLI::App* validate = app.add_subcommand("validate", "run a scene through the reference and parallel paths side by side");
  validate->add_option("scene", validate_path, "scene file; none: the built-in beam_melt");
  validate->add_option("--steps", validate_options.steps, "steps to compare")->check(CLI::PositiveNumber);
  validate->add_option("--tolerance", validate_options.tolerance, "largest allowed deviation")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (threads > 0) omp_set_num_threads(threads);
  if (!path_name.empty()) run_options.path = path_name == "reference" ? molten::Path::reference : molten::Path::parallel;
  run_options.progress = !quiet;

  try {
    if (*run) {
      molten::scene::Scene s = load(scene_path, scale);
      molten::apply_overrides(s, run_options);
      molten::run_scene(s, run_options, stdout);
    } else if (*info) {
      molten::print_scene_info(load(info_path, scale), stdout);
    } else if (*validate) {
      return molten::validate_scene(load(validate_path, 1), validate_options, stdout) ? kExitOk : kExitDeviation;
    }
  } catch (const molten::scene::SceneError& e) {
    std::fprintf(stderr, "%s\nmolten: the scene is invalid; nothing was run or written\n", e.what());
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
