#pragma once
// Long-run energy drift of velocity Verlet in the NVE ensemble: a small
// periodic FCC crystal, heat off (psi frozen at 0, so E_K + E_P is the
// conserved quantity), at a stated fraction of the mechanical stability
// estimate (docs/tradeoff.md, "Stability at the extremes").

#include <cstddef>
#include <cstdint>
#include <functional>

namespace molten::analysis {

struct NveDriftSettings {
  int cells = 3;              // periodic FCC block of cells^3 unit cells (4 particles each)
  double fraction = 0.25;     // dt = fraction * the estimate of the initial state
  long steps = 1'000'000;
  long sample_every = 100;    // steps between energy samples (each costs a kernel pass)
  double r_b = 1.3;           // first shell only: the crystal holds (docs/model.md, "3-D close packing")
  double r_a = 1.0;           // the weight's inner end; at r_o (the seed's choice) w'' jumps at the first shell
  double jitter = 0.02;       // initial displacements, uniform in [-jitter, jitter) per axis
  double speed = 0.05;        // initial velocities, uniform in [-speed, speed) per axis
  std::uint64_t seed = 7;
};

struct NveDrift {
  std::size_t particles = 0;
  double dt_estimate = 0.0, dt = 0.0;
  double duration = 0.0;        // steps * dt
  double energy0 = 0.0;         // E_K + E_P at t = 0
  double kinetic_mean = 0.0;    // mean E_K per particle over the samples: the warmth
  // (E - E0) / N against t, least-squares slope: e_o per particle per unit time.
  double drift_rate = 0.0;
  double max_deviation = 0.0;   // max |E - E0| / N over the samples
  double final_deviation = 0.0; // (E - E0) / N at the end
};

// progress(step, (E - E0) / N) after every sample.
NveDrift measure_nve_drift(const NveDriftSettings& settings,
                           const std::function<void(long, double)>& progress = {});

}  // namespace molten::analysis
