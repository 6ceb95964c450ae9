#pragma once

namespace molten {

// What a kernel call returns besides the columns it writes.
struct KernelResult {
  // E_P with each pair counted once (the seed's sums 6.10-6.12 count each pair
  // twice); zero unless the energy tally was asked for.
  double potential_energy = 0.0;
};

}  // namespace molten
