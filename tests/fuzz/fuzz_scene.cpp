// Fuzz target: the scene reader and validator (TOML text to a validated Scene).
#include <cstdint>
#include <string_view>

#include "scene/scene_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    molten::scene::read_scene_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const molten::scene::SceneError&) {
  }
  return 0;
}
