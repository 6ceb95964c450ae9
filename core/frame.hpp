#pragma once
// What an output writer sees of a simulation at one instant.

#include "box.hpp"
#include "particle_store.hpp"

namespace molten {

struct FrameView {
  const ParticleStore& store;
  const Box& box;
  long step = 0;
  double time = 0.0;
  double specific_heat = 1.0;  // the material's sigma; the store's column wins when present

  // theta_i = psi_i / (sigma_i m_i), eq. 6.5.
  [[nodiscard]] double temperature(std::size_t i) const {
    const double sigma = store.has_specific_heat() ? store.specific_heat[i] : specific_heat;
    return store.psi[i] / (sigma * store.mass[i]);
  }
};

}  // namespace molten
