#pragma once
// A scene's run with its outputs: thermo table, frames (XYZ, VTK, PNG),
// checkpoints and a progress display. The `molten run` command.

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "memory_estimate.hpp"
#include "scene/scene.hpp"

namespace molten {

struct RunOptions {
  std::optional<long> steps;       // overrides the scene's
  std::optional<double> duration;  // simulated time; overrides steps
  std::optional<std::string> out_dir;
  std::optional<long> thermo_every, frames_every, checkpoint_every;
  std::optional<std::string> resume;  // checkpoint file to continue from
  std::optional<Path> path;
  std::optional<Precision> precision;  // the parallel kernel's pair arithmetic
  std::optional<scene::Preset> preset;  // replaces the scene's dt, precision and heat substeps
  bool progress = true;  // a bar on a terminal, plain lines otherwise
  // Refuse, before building anything, a scene whose memory estimate exceeds it (none: no check).
  std::optional<MemoryLimit> memory_limit;
  // Set asynchronously, e.g. by a signal handler, to the number of the signal
  // that asks the run to stop: the current step is finished, the thermo row
  // and a checkpoint of that step are written, and run_scene returns.
  const std::atomic<int>* stop = nullptr;
};

struct RunResult {
  long step = 0;                       // the step the run ended at
  std::filesystem::path checkpoint;    // the checkpoint written there
  int stopped_by = 0;                  // the signal that stopped it early; 0: it ran to its end
};

// Applies the command line's overrides to the scene.
void apply_overrides(scene::Scene& scene, const RunOptions& options);

// Runs the scene to its step count (or until options.stop is set), writing its
// outputs under outputs.dir; prints a summary to `log`. Throws
// MemoryLimitError before building when the scene would not fit
// options.memory_limit, and otherwise on failure.
RunResult run_scene(const scene::Scene& scene, const RunOptions& options, std::FILE* log);

}  // namespace molten
