#pragma once
// Lattice builders: FCC and HCP blocks and 2-D hexagonal sheets whose nearest
// neighbours sit exactly at the spacing r_o.

#include <array>
#include <cstdint>

#include "box.hpp"
#include "particle_store.hpp"

namespace molten {

enum class LatticeKind { fcc, hcp, hex_sheet };

struct LatticeSpec {
  LatticeKind kind = LatticeKind::fcc;
  // Unit cells along x, y, z (z is ignored for a sheet). FCC: cubic cells of side
  // sqrt(2) r_o with 4 particles; HCP: orthorhombic cells r_o x sqrt(3) r_o x
  // sqrt(8/3) r_o with 4; hexagonal sheet: r_o x sqrt(3) r_o with 2, in the plane z = origin.z.
  std::array<int, 3> cells{4, 4, 4};
  double spacing = 1.0;  // nearest-neighbour distance r_o
  Vec3 origin = Vec3::Zero();
  double mass = 1.0;
  double psi = 0.0;
  std::int32_t material = 0;
  // Each coordinate is displaced by a uniform value in [-jitter, jitter) (units
  // of length) drawn from Random(seed); a sheet stays in its plane.
  double jitter = 0.0;
  std::uint64_t seed = 1;
};

// Appends the lattice to the store; returns the number of particles added.
std::size_t add_lattice(ParticleStore& store, const LatticeSpec& spec);

// The lattice's own periodic cell: a box that tiles it without gaps or overlaps.
// A sheet's box is periodic in x and y and open in z.
Box lattice_box(const LatticeSpec& spec);

// Number of particles add_lattice will add.
std::size_t lattice_count(const LatticeSpec& spec);

}  // namespace molten
