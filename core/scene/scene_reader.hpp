#pragma once
// Reading a scene file (TOML) into a validated Scene. Nothing runs and nothing
// is written until the whole file is valid; every problem found is reported
// at once, each with file, line, column, key and a hint.

#include <string>
#include <string_view>

#include "scene/diagnostics.hpp"
#include "scene/scene.hpp"

namespace molten::scene {

// Throws SceneError listing every problem, or when the file cannot be read.
Scene read_scene_file(const std::string& path);
// The same for text already in memory; `name` stands for the file in messages.
Scene read_scene_text(std::string_view text, const std::string& name);

// Multiplies every length of the scene's geometry (bodies, objects, sources,
// box, camera) and the lattice cell counts by `factor`, and region powers by
// factor^3: `molten run --scale 2` makes a block scene 8 times as many particles.
void scale_scene(Scene& scene, int factor);

}  // namespace molten::scene
