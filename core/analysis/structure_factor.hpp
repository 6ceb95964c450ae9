#pragma once
// The static structure factor S(q) = |sum_j exp(i q.x_j)|^2 / N of particle
// positions, and a crystallinity order parameter from its Bragg peaks.

#include <array>
#include <vector>

#include "core/analysis/grid.hpp"
#include "core/lattice.hpp"

namespace molten::analysis {

// Direct sum over the particles: O(N) per q, any q.
double structure_factor(const ParticleStore& store, const Vec3& q);

// S at every wave vector q = 2 pi m / L the grid resolves, through FFTW of the
// cloud-in-cell density. The deposit's window (prod sinc^2(pi m_a / n_a)) is
// divided out; what remains is aliasing, small for |m_a| << n_a / 2.
class GridStructureFactor {
 public:
  GridStructureFactor(const ParticleStore& store, const Grid& grid);
  // S(2 pi m / L) for |m_a| <= n_a / 2 (m[2] ignored in 2-D).
  [[nodiscard]] double at(std::array<int, 3> m) const;
  [[nodiscard]] const Grid& grid() const { return grid_; }

 private:
  Grid grid_;
  std::array<int, 3> shape_{};  // the r2c half spectrum's extents
  std::vector<double> s_;
};

// The lattice's first Bragg vectors in add_lattice's orientation, one of each
// +-q pair, at which every site of the perfect lattice scatters in phase:
//   fcc        2 pi / a {1,1,1} and {2,0,0}, a = sqrt(2) r_o (7 vectors)
//   hex_sheet  the six first-shell vectors, |q| = 4 pi / (sqrt(3) r_o) (3)
//   hcp        in the orthorhombic cell (r_o, sqrt(3) r_o, sqrt(8/3) r_o):
//              (0,0,2), (2,0,0), (1,+-3,0) (4)
std::vector<Vec3> bragg_vectors(LatticeKind kind, double spacing);

// Mean of S(q) / N over bragg_vectors: 1 for the perfect lattice (also a finite,
// open block), about 1/N for random positions. Translations leave it unchanged;
// a rotated or strained crystal reads low.
double crystallinity(const ParticleStore& store, LatticeKind kind, double spacing);

}  // namespace molten::analysis
