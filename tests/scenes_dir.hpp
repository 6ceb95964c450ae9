#pragma once
// Where the ready scenes live, found from this file's own path.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace molten::testing {

inline std::filesystem::path scenes_dir() {
  return std::filesystem::path(__FILE__).parent_path().parent_path() / "scenes";
}

inline std::vector<std::filesystem::path> ready_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(scenes_dir())) {
    if (e.path().extension() == ".toml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace molten::testing
