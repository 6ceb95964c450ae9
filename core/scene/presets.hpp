#pragma once
// Named trade-offs of speed against accuracy: a preset fixes the time step as
// a fraction of the stability estimate, the pair arithmetic's precision and
// the heat substeps (the study program sets the same knobs one by one). docs/tradeoff.md measures each one's error and cost
// (perf/tradeoff_study.sh) and says where the fractions come from.

#include <optional>
#include <string>
#include <string_view>

#include "scene/scene.hpp"

namespace molten::scene {

const char* to_string(Preset p);
std::optional<Preset> preset_named(std::string_view name);
inline constexpr const char* kPresetNames = "draft, balanced or accurate";

// The knobs a preset sets; the study program sets them one by one too.
struct Numerics {
  // dt as a fraction of the initial state's stability estimate: the mechanical
  // one, or the heat one for a scene with mechanics off.
  double dt_fraction = 0.2;
  Precision precision = Precision::fp64;  // mixed falls back to double where it does not cover the model
  bool auto_heat_substeps = true;         // substeps from the heat estimate (heat_substeps_for)
};

Numerics numerics_of(Preset p);

// Applies the knobs: dt from the estimate of the scene's initial state (built
// once here), the step count and the output intervals rescaled so that the
// simulated duration and the time between outputs stay as the scene has them.
// Deterministic in the scene, so a resumed run computes the same dt.
void apply_numerics(Scene& scene, const Numerics& numerics);

// The scene with its preset (Scene::preset) applied; the scene itself when it has none.
Scene resolved(const Scene& scene);

}  // namespace molten::scene
