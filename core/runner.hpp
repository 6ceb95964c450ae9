#pragma once
// A scene's run with its outputs: thermo table, frames (XYZ, VTK, PNG),
// checkpoints and a progress display. The `molten run` command.

#include <cstdio>
#include <optional>
#include <string>

#include "scene/scene.hpp"

namespace molten {

struct RunOptions {
  std::optional<long> steps;       // overrides the scene's
  std::optional<double> duration;  // simulated time; overrides steps
  std::optional<std::string> out_dir;
  std::optional<long> thermo_every, frames_every, checkpoint_every;
  std::optional<std::string> resume;  // checkpoint file to continue from
  std::optional<Path> path;
  bool progress = true;  // a bar on a terminal, plain lines otherwise
};

// Applies the command line's overrides to the scene.
void apply_overrides(scene::Scene& scene, const RunOptions& options);

// Runs the scene to its step count, writing its outputs under outputs.dir;
// prints a summary to `log`. Throws on failure, after writing a final
// checkpoint of the last good state where one can be written.
void run_scene(const scene::Scene& scene, const RunOptions& options, std::FILE* log);

}  // namespace molten
