#pragma once
// A per-particle local order: the fraction of its initial bonds a particle still
// has. 1 in an intact solid, falling towards 0 where the material has melted and
// flowed, so a melt front shows as a band of intermediate values.

#include <span>
#include <vector>

#include "core/box.hpp"
#include "core/particle_store.hpp"

namespace molten::analysis {

struct Bond {
  ParticleId a = 0, b = 0;  // by id, so bonds survive reordering
};

// Every pair closer than `radius` (minimum image along periodic axes), once.
// A cell-grid search: O(N) for a condensed system.
std::vector<Bond> bonds_within(const ParticleStore& store, const Box& box, double radius);

// Per particle of `current` (its index order): the fraction of its bonds in
// `initial` still shorter than `radius`. A bond to a particle no longer present
// counts as broken; a particle with no initial bond reads 1 (nothing to lose).
std::vector<double> bond_fraction(std::span<const Bond> initial, const ParticleStore& current, const Box& box,
                                  double radius);

// The same from the initial store: bonds_within(initial, box, radius) first.
// Keep the bonds and call the overload above when measuring many frames.
std::vector<double> bond_fraction(const ParticleStore& initial, const ParticleStore& current, const Box& box,
                                  double radius);

}  // namespace molten::analysis
