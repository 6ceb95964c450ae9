#pragma once
// `molten info`: what a scene will cost and which kernel it runs, before running it.

#include <cstdio>

#include "scene/scene.hpp"

namespace molten {

void print_scene_info(const scene::Scene& scene, std::FILE* out);

}  // namespace molten
