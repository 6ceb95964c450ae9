#pragma once
// The built-in demo: an FCC block, cold except for a hot slab at one end,
// whose temperature spreads along x while the lattice softens where it is warm.

#include <cstdio>

#include "simulation.hpp"

namespace molten {

struct DemoSettings {
  int cells_x = 16, cells_yz = 6;  // FCC unit cells (4 particles each)
  double hot_psi = 6.0;            // psi of the hot slab (h e_o = 12 is the validity limit)
  double conductivity = 5.0;
  // Nearest neighbours only: with the seed's r_b = sqrt(3) r_o the FCC lattice's
  // second shell (sqrt(2) r_o, weight 0.4) pulls so hard that the crystal
  // collapses into dense clusters (docs/model.md, "3-D close packing").
  double r_b = 1.3;
  double dt = 0.01;
  long steps = 2000;
  long report_every = 200;
  int slabs = 8;                   // temperature profile resolution along x
  Path path = Path::parallel;
};

// The demo system at step 0: periodic box, hot slab in the first 1/8 of x.
Simulation make_demo(const DemoSettings& settings);

// Runs the demo, printing a table of the temperature profile to `out`.
void run_demo(const DemoSettings& settings, std::FILE* out);

}  // namespace molten
