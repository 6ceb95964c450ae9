#pragma once
// What an output writer sees of a simulation at one instant.

#include <span>

#include "box.hpp"
#include "particle_store.hpp"

namespace molten {

struct FrameView {
  const ParticleStore& store;
  const Box& box;
  long step = 0;
  double time = 0.0;
  double specific_heat = 1.0;  // the material's sigma; the store's column wins when present
  // Optional, in store order: the fraction of its initial bonds each particle
  // still has (analysis/bonds.hpp); writers add it as a column when present.
  std::span<const double> bond_fraction = {};

  // theta_i = psi_i / (sigma_i m_i), eq. 6.5.
  [[nodiscard]] double temperature(std::size_t i) const {
    const double sigma = store.has_specific_heat() ? store.specific_heat[i] : specific_heat;
    return store.psi[i] / (sigma * store.mass[i]);
  }
};

}  // namespace molten
