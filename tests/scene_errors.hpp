#pragma once
// The diagnostics of a scene text that must be rejected.

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "core/scene/scene_reader.hpp"

namespace molten::testing {

// The reader's diagnostics (none, and a test failure, if the scene is accepted).
inline std::vector<scene::Diagnostic> errors_of(std::string_view text) {
  try {
    scene::read_scene_text(text, "test.toml");
  } catch (const scene::SceneError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "the scene was accepted:\n" << text;
  return {};
}

}  // namespace molten::testing
