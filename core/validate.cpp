#include "validate.hpp"

#include <fmt/core.h>

#include <cmath>
#include <unordered_map>

#include "scene/presets.hpp"
#include "scene/scene_builder.hpp"

namespace molten {

bool validate_scene(const scene::Scene& scene, const ValidateOptions& options, std::FILE* log) {
  scene::Scene ref_scene = scene::resolved(scene), par_scene = scene::resolved(scene);
  ref_scene.path = Path::reference;
  par_scene.path = Path::parallel;
  Simulation ref = scene::build_simulation(ref_scene);
  Simulation par = scene::build_simulation(par_scene);
  fmt::print(log, "molten validate: scene \"{}\", {} particles, {} steps, tolerance {}\n", scene.name,
             ref.store().size(), options.steps, options.tolerance);
  fmt::print(log, "{:>7} {:>12} {:>12} {:>12}\n", "step", "max |dx|", "max |dv|", "max |dpsi|");
  bool ok = true;
  for (long k = 0; k < options.steps; ++k) {
    ref.step();
    par.step();
    // The parallel path reorders its store; match particles by id.
    std::unordered_map<ParticleId, std::size_t> index;
    const ParticleStore& r = ref.store();
    const ParticleStore& p = par.store();
    for (std::size_t i = 0; i < r.size(); ++i) index[r.id[i]] = i;
    double dx = 0.0, dv = 0.0, dpsi = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t j = index.at(p.id[i]);
      dx = std::max(dx, par.box().minimum_image(p.position(i) - r.position(j)).cwiseAbs().maxCoeff());
      dv = std::max(dv, (p.velocity(i) - r.velocity(j)).cwiseAbs().maxCoeff());
      dpsi = std::max(dpsi, std::abs(p.psi[i] - r.psi[j]));
    }
    const bool step_ok = dx <= options.tolerance && dv <= options.tolerance && dpsi <= options.tolerance;
    ok = ok && step_ok;
    fmt::print(log, "{:>7} {:>12.3e} {:>12.3e} {:>12.3e}{}\n", par.step_count(), dx, dv, dpsi,
               step_ok ? "" : "  exceeds the tolerance");
  }
  fmt::print(log, "molten validate: {}\n", ok ? "passed" : "FAILED");
  return ok;
}

}  // namespace molten
