#pragma once
// Turning a validated Scene into particles and a ready Simulation.

#include "scene/scene.hpp"
#include "simulation.hpp"

namespace molten::scene {

struct Built {
  ParticleStore store;
  Box box;
};

// The particles of every body, and the scene's box (or an open box around them).
Built build_particles(const Scene& scene);

// The particle count build_particles() will produce, without building them
// (spheres are counted by carving, which costs as much as building them).
std::size_t count_particles(const Scene& scene);

// A Simulation at step 0. With heat substeps "auto" they are chosen from the
// stability estimate of the initial state.
Simulation build_simulation(const Scene& scene);

}  // namespace molten::scene
