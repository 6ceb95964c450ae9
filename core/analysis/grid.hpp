#pragma once
// A periodic orthorhombic grid of nodes for continuum fields (2-D or 3-D), and
// the transfer of particle values to it and back by cloud-in-cell weights.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "core/box.hpp"
#include "core/particle_store.hpp"

namespace molten::analysis {

// Nodes at lo + (i, j, k) * lengths / n, periodic along every grid axis. In 2-D
// the grid spans x and y (n[2] == 1) and z is ignored. Storage is row-major
// with the last grid axis fastest, FFTW's order.
struct Grid {
  int dimension = 3;
  std::array<int, 3> n{1, 1, 1};
  Vec3 lo = Vec3::Zero();
  Vec3 lengths = Vec3::Ones();

  // The grid over a box that is periodic along its first `dimension` axes;
  // throws std::invalid_argument otherwise.
  static Grid over(const Box& box, std::array<int, 3> nodes, int dimension);

  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(n[2]);
  }
  [[nodiscard]] double spacing(int axis) const { return lengths[axis] / n[axis]; }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n[2]) +
           static_cast<std::size_t>(k);
  }
  [[nodiscard]] Vec3 node(int i, int j, int k) const;
};

// The signed wave number of FFT index m on an axis of n nodes.
inline int wave_number(int m, int n) { return m <= n / 2 ? m : m - n; }

// The 2^d nodes around a point and their multilinear (cloud-in-cell) weights,
// which sum to 1. The point is wrapped into the grid's period first.
struct CicStencil {
  std::array<std::size_t, 8> node{};
  std::array<double, 8> weight{};
  int count = 0;
};
CicStencil cic_stencil(const Grid& grid, const Vec3& p);

// Deposits one value per particle with cloud-in-cell weights and divides each
// node by the weight it received: a local weighted mean, second order in the node
// spacing over a lattice, first order where the particles are irregular around a
// node. Every node must receive a deposit (the grid no finer than the particles);
// throws std::invalid_argument naming the first node that did not.
std::vector<double> sample_to_grid(const Grid& grid, const ParticleStore& store, std::span<const double> values);

// The field's multilinear interpolant at each particle's position: exact at the
// nodes, O(h^2) between them.
std::vector<double> interpolate_to_particles(const Grid& grid, std::span<const double> field,
                                             const ParticleStore& store);

}  // namespace molten::analysis
