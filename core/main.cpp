// molten: the command-line program.

#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "demo.hpp"

namespace {
// Exit codes a script can rely on.
constexpr int kExitOk = 0;
constexpr int kExitUsage = 2;
constexpr int kExitRuntime = 3;
constexpr int kExitNonFinite = 4;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"molten: thermal particles that soften, melt, flow and freeze"};
  app.require_subcommand(1);

  molten::DemoSettings demo;
  int threads = 0;
  std::string path = "parallel";
  CLI::App* run = app.add_subcommand("run", "run the built-in demo: a heated FCC block whose temperature spreads");
  run->add_option("--steps", demo.steps, "number of steps")->check(CLI::PositiveNumber);
  run->add_option("--report-every", demo.report_every, "steps between profile lines")->check(CLI::PositiveNumber);
  run->add_option("--dt", demo.dt, "time step")->check(CLI::PositiveNumber);
  run->add_option("--cells", demo.cells_x, "FCC cells along x (the block is cells x 6 x 6)")
      ->check(CLI::Range(4, 4096));
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run->add_option("--path", path, "parallel or reference")->check(CLI::IsMember({"parallel", "reference"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (threads > 0) omp_set_num_threads(threads);
  demo.path = path == "reference" ? molten::Path::reference : molten::Path::parallel;

  try {
    molten::run_demo(demo, stdout);
  } catch (const molten::NonFiniteError& e) {
    std::fprintf(stderr, "molten: %s\n", e.what());
    return kExitNonFinite;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "molten: %s\n", e.what());
    return kExitRuntime;
  }
  return kExitOk;
}
