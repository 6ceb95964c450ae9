// Long-run NVE energy drift of velocity Verlet (docs/tradeoff.md, "Stability
// at the extremes").
//
//   molten_nve_drift [steps] [fraction] [cells] [r_a]
//
// steps: default 1e6; fraction: dt as a fraction of the mechanical estimate
// (default 0.25); cells: the periodic FCC block's unit cells per side
// (default 3, 108 particles); r_a: the weight's inner end (default r_o, where
// the first shell sits on the jump of w''). Progress goes to stderr every 10 %.

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/analysis/nve_drift.hpp"

int main(int argc, char** argv) {
  using namespace molten::analysis;
  NveDriftSettings settings;
  if (argc > 1) settings.steps = std::atol(argv[1]);
  if (argc > 2) settings.fraction = std::atof(argv[2]);
  if (argc > 3) settings.cells = std::atoi(argv[3]);
  if (argc > 4) settings.r_a = std::atof(argv[4]);
  if (settings.steps < 1 || !(settings.fraction > 0.0) || settings.cells < 3 || !(settings.r_a > 0.0 && settings.r_a < settings.r_b)) {
    std::fprintf(stderr, "usage: molten_nve_drift [steps >= 1] [fraction > 0] [cells >= 3] [0 < r_a < 1.3]\n");
    return 2;
  }
  const long tenth = std::max(1L, settings.steps / 10);
  const NveDrift r = measure_nve_drift(settings, [&](long step, double deviation) {
    if (step % tenth < settings.sample_every) std::fprintf(stderr, "step %ld: (E - E0) / N = %.3e\n", step, deviation);
  });
  std::printf("particles %zu, r_a = %.3g, dt = %.4g = %.3g x the estimate %.4g, %ld steps (t = %.4g)\n", r.particles,
              settings.r_a, r.dt, settings.fraction, r.dt_estimate, settings.steps, r.duration);
  std::printf("E0 / N = %.6f e_o, mean E_K / N = %.4g e_o\n", r.energy0 / static_cast<double>(r.particles),
              r.kinetic_mean);
  std::printf("drift %.3e e_o per particle per unit time; max |E - E0| / N = %.3e, final %.3e e_o\n", r.drift_rate,
              r.max_deviation, r.final_deviation);
  return 0;
}
