#pragma once
// The particle heat model (eq. 6.6-6.7) against the continuum (eq. 6.4): both
// start from the same smooth temperature field on the same periodic box, run to
// the same time, and the particles' temperatures are compared with the spectral
// solution at their positions.

#include <array>
#include <cstddef>

#include "core/analysis/spectral_heat.hpp"
#include "kernels/pair_model.hpp"

namespace molten::analysis {

// The diffusivity the scaling gives in the bulk of a lattice with cubic (3-D) or
// hexagonal (2-D) symmetry, in units of k / (sigma m): 1 for `dimension`, and
// for `seed` and `symmetric` (r^2/4, eq. 6.7) 1 in 2-D but 2/3 in 3-D
// (docs/model.md, "Heat scalings").
double bulk_diffusivity_factor(HeatScaling scaling, int dimension);

// A fixed smooth field of a few low modes (wave numbers up to 2 per axis) with
// mean 1 and amplitude of order 0.1, in 2-D or 3-D.
double low_modes(const Vec3& s, int dimension);

struct ContinuumCase {
  int dimension = 3;                  // 3: periodic FCC block; 2: periodic hexagonal sheet
  std::array<int, 3> cells{8, 8, 8};  // lattice cells (LatticeSpec; z ignored in 2-D)
  HeatScaling scaling = HeatScaling::dimension;
  Material material;                  // sigma and k (and r_b, which sets N_i)
  double mass = 1.0;
  double dt = 0.02;                   // must be below the heat stability limit
  double time = 1.0;                  // compared at the whole step nearest this time
  PeriodicField theta0;               // the initial field; empty: low_modes(s, dimension)
};

// Over the particles, of theta_particle - theta_continuum.
struct ErrorNorms {
  double diffusivity = 0.0;  // the continuum's D
  double rms = 0.0;
  double max = 0.0;
};

struct ContinuumError {
  ErrorNorms nominal;  // against D = k / (sigma m), what eq. 6.4 asks for
  ErrorNorms bulk;     // against D = bulk_diffusivity_factor * k / (sigma m), what the scaling gives
  double time = 0.0;
  std::size_t particles = 0;
  long steps = 0;
};

// Runs the case: a Simulation with mechanics off (particles stay on the lattice)
// and SpectralHeat solutions on the lattice's box, on a grid of 2 nodes per cell
// edge that holds every site, so reading it at the particles is exact. Throws std::invalid_argument
// when dt exceeds the heat stability limit.
ContinuumError compare_with_continuum(const ContinuumCase& c);

}  // namespace molten::analysis
