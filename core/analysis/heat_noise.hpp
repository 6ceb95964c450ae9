#pragma once
// How noisy the heat sum of eq. 6.7 is in a warm solid: thermal displacements
// move neighbours across r_b, so n_i and d psi/dt jump from particle to
// particle and from moment to moment. Measures the seed's full-strength sum
// against the smooth w(r)-weighted one on the same configurations
// (docs/model.md, "The heat sum's neighbourhood").
//
// The warm solid is a periodic FCC lattice with independent random
// displacements (an Einstein solid), not a trajectory: at the seed's
// r_b = sqrt(3) r_o an FCC block collapses by itself (docs/model.md), and a
// frozen displacement field isolates what thermal motion does to N_i.

#include <cstdint>

#include "kernels/pair_model.hpp"

namespace molten::analysis {

struct HeatNoiseSettings {
  int cells = 6;          // periodic FCC block of cells^3 unit cells (4 particles each)
  double r_b = 1.7320508075688772;  // the seed's sqrt(3) r_o: the third shell sits on it
  double displacement = 0.05;  // each coordinate displaced uniformly in [-d, d): the warmth
  int samples = 10;       // independent configurations (seeds 1..samples)
};

struct HeatSumStatistics {
  double n_mean = 0.0, n_std = 0.0;  // n_i over particles and snapshots
  double n_min = 0.0, n_max = 0.0;
  // RMS of d psi/dt after removing its best fit by the imposed mode
  // theta = 1 + 0.1 sin(q x), relative to the fitted mode's amplitude.
  double rate_noise = 0.0;
};

struct HeatNoise {
  HeatSumStatistics full, smooth;
  double rms_displacement = 0.0;  // RMS |u| per particle (d for uniform [-d, d) per axis)
};

HeatNoise measure_heat_noise(const HeatNoiseSettings& settings);

}  // namespace molten::analysis
