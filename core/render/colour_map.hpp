#pragma once
// The temperature colour map: dark indigo (cold) through purple, red and
// orange to pale yellow (hot). Luminance rises monotonically along it, so the
// hotter of two particles always looks brighter, also in greyscale print, and
// the cold end stays distinguishable from a dark background (unlike inferno's black).

#include <array>
#include <cmath>

#include "image.hpp"

namespace molten::render {

struct ColourStop {
  double at;  // position in [0, 1]
  Rgb colour;
};

// Control points, interpolated linearly in sRGB; sRGB luminance 28, 42, 71,
// 109, 173, 212, 247 at the stops.
inline constexpr std::array<ColourStop, 7> kTemperatureStops{{
    {0.00, {30, 20, 100}},
    {0.20, {85, 20, 140}},
    {0.40, {160, 40, 120}},
    {0.60, {225, 80, 60}},
    {0.80, {250, 165, 30}},
    {0.90, {252, 215, 70}},
    {1.00, {255, 250, 200}},
}};

// Colour of a particle whose temperature is not finite: neutral grey, so a
// broken particle stays visible without pretending to have a temperature.
inline constexpr Rgb kNonFiniteColour{128, 128, 128};

// The colour at u in [0, 1]; u outside is clamped to the nearest end.
inline Rgb colour_map(double u) {
  if (!std::isfinite(u)) return kNonFiniteColour;
  if (u <= kTemperatureStops.front().at) return kTemperatureStops.front().colour;
  if (u >= kTemperatureStops.back().at) return kTemperatureStops.back().colour;
  std::size_t k = 1;
  while (kTemperatureStops[k].at < u) ++k;
  const ColourStop& a = kTemperatureStops[k - 1];
  const ColourStop& b = kTemperatureStops[k];
  const double s = (u - a.at) / (b.at - a.at);
  const auto mix = [s](std::uint8_t p, std::uint8_t q) {
    return static_cast<std::uint8_t>(std::lround(p + s * (q - p)));
  };
  return {mix(a.colour.r, b.colour.r), mix(a.colour.g, b.colour.g), mix(a.colour.b, b.colour.b)};
}

// The map's position of temperature t in [t_min, t_max]; the middle when the range is empty.
inline double colour_position(double t, double t_min, double t_max) {
  return t_max > t_min ? (t - t_min) / (t_max - t_min) : 0.5;
}

}  // namespace molten::render
