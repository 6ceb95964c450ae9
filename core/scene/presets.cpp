#include "scene/presets.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scene/scene_builder.hpp"

namespace molten::scene {

const char* to_string(Preset p) {
  switch (p) {
    case Preset::draft: return "draft";
    case Preset::balanced: return "balanced";
    case Preset::accurate: return "accurate";
  }
  return "?";
}

std::optional<Preset> preset_named(std::string_view name) {
  for (Preset p : {Preset::draft, Preset::balanced, Preset::accurate}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

// The fractions are where docs/tradeoff.md's study puts each preset on the
// error-cost front of beam_melt, heat_bar and nve_block. Every preset is
// double: mixed precision was measured no faster (docs/tradeoff.md).
Numerics numerics_of(Preset p) {
  switch (p) {
    case Preset::draft: return {0.4, Precision::fp64, true};
    case Preset::balanced: return {0.2, Precision::fp64, true};
    case Preset::accurate: return {0.1, Precision::fp64, true};
  }
  return {};
}

void apply_numerics(Scene& scene, const Numerics& numerics) {
  if (!(numerics.dt_fraction > 0.0) || !std::isfinite(numerics.dt_fraction)) {
    throw std::invalid_argument("numerics: dt_fraction must be positive and finite");
  }
  const StabilityEstimate estimate = build_simulation(scene).stability();
  const double limit = scene.integrator.mechanics ? estimate.dt_mechanics : estimate.dt_heat;
  if (!std::isfinite(limit)) return;  // no pairs: the scene's own dt stands
  const double old_dt = scene.integrator.dt;
  // Three significant digits, rounded down: a dt a user can read and type.
  const double raw = numerics.dt_fraction * limit;
  const double unit = std::pow(10.0, std::floor(std::log10(raw)) - 2.0);
  const double dt = std::floor(raw / unit) * unit;
  const auto rescale = [&](long steps) {
    return steps > 0 ? std::max(1L, std::lround(static_cast<double>(steps) * old_dt / dt)) : steps;
  };
  scene.steps = rescale(scene.steps);
  scene.outputs.thermo_every = rescale(scene.outputs.thermo_every);
  scene.outputs.frames_every = rescale(scene.outputs.frames_every);
  scene.outputs.checkpoint_every = rescale(scene.outputs.checkpoint_every);
  scene.integrator.dt = dt;
  scene.integrator.precision =
      numerics.precision == Precision::mixed && mixed_precision_covers(scene.model) ? Precision::mixed : Precision::fp64;
  scene.auto_heat_substeps = numerics.auto_heat_substeps;
  if (!numerics.auto_heat_substeps) scene.integrator.heat_substeps = 1;
}

Scene resolved(const Scene& scene) {
  Scene s = scene;
  if (s.preset) {
    apply_numerics(s, numerics_of(*s.preset));
    s.preset.reset();
  }
  return s;
}

}  // namespace molten::scene
