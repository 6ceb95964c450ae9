#pragma once
// Scenes compiled into the program.

#include <string_view>

namespace molten {

// scenes/beam_melt.toml, as it was at build time.
std::string_view builtin_beam_melt();

}  // namespace molten
