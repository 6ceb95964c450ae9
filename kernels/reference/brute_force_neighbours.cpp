#include "kernels/reference/brute_force_neighbours.hpp"

namespace molten::reference {

NeighbourSets brute_force_neighbours(const ParticleStore& store, const Box& box, double range2) {
  const std::size_t n = store.size();
  NeighbourSets sets(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 d = box.minimum_image(store.position(j) - store.position(i));
      if (d.squaredNorm() < range2) sets[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return sets;
}

}  // namespace molten::reference
