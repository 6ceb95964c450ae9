#pragma once
// `molten validate`: a scene through the reference and the parallel path side
// by side, step by step, against stated tolerances.

#include <cstdio>

#include "scene/scene.hpp"

namespace molten {

struct ValidateOptions {
  long steps = 20;
  // Largest allowed deviation of positions (minimum image), velocities and psi.
  // The paths sum in different orders, so they differ by round-off that the
  // dynamics amplify; 1e-8 in the model's units holds for tens of steps.
  double tolerance = 1e-8;
};

// Prints the largest deviations per step to `log`; returns true when every
// step stayed within the tolerance.
bool validate_scene(const scene::Scene& scene, const ValidateOptions& options, std::FILE* log);

}  // namespace molten
