#pragma once
// The reference path's own neighbour search: every pair tested, O(N^2). It is
// the oracle the cell grid and Verlet lists are checked against.

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particle_store.hpp"

namespace molten::reference {

// sets[i]: every j != i with minimum-image r^2 < range2, ascending.
using NeighbourSets = std::vector<std::vector<std::uint32_t>>;

NeighbourSets brute_force_neighbours(const ParticleStore& store, const Box& box, double range2);

}  // namespace molten::reference
