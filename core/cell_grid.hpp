#pragma once
// A uniform cell grid binning particles by position: the first stage of the
// neighbour search. Cells are at least `min_cell_size` wide, so every pair
// closer than that lies in the same or adjacent cells.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "particle_store.hpp"

namespace molten {

class CellGrid {
 public:
  // Bins all particles. Along a periodic axis the grid covers [lo, hi) of the
  // box (positions must be wrapped); along an open one it covers the particles'
  // bounding box, wherever they went. The cell count is capped at
  // max_cells_per_particle * N + 8 by widening cells, so memory stays O(N)
  // however far the particles spread. Throws on a non-finite position.
  void build(const ParticleStore& store, const Box& box, double min_cell_size);
  // The same from raw coordinates; `ids` (may be null) only name a particle in errors.
  void build(const double* x, const double* y, const double* z, std::size_t n, const ParticleId* ids, const Box& box,
             double min_cell_size);

  [[nodiscard]] std::array<int, 3> dims() const { return dims_; }
  [[nodiscard]] std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  [[nodiscard]] std::uint32_t cell_of(std::size_t i) const { return cell_of_[i]; }
  // Particles of cell c, in ascending index order.
  [[nodiscard]] const std::uint32_t* begin(std::uint32_t c) const { return order_.data() + cell_start_[c]; }
  [[nodiscard]] const std::uint32_t* end(std::uint32_t c) const { return order_.data() + cell_start_[c + 1]; }
  // All particles sorted by cell (the order spatial reordering applies).
  [[nodiscard]] const std::vector<std::uint32_t>& cell_order() const { return order_; }
  // Where cell c's particles start in cell_order(); cell_start(c + 1) is where they end.
  [[nodiscard]] std::size_t cell_start(std::uint32_t c) const { return cell_start_[c]; }

  // The distinct cells adjacent to c (c included), written to out; returns how many.
  // Periodic axes wrap; with fewer than 3 cells along an axis duplicates are removed.
  int stencil(std::uint32_t c, std::array<std::uint32_t, 27>& out) const;

  [[nodiscard]] std::size_t bytes() const;

  static constexpr std::size_t max_cells_per_particle = 2;

 private:
  std::array<int, 3> dims_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  Vec3 origin_ = Vec3::Zero();
  Vec3 inv_cell_ = Vec3::Ones();
  std::vector<std::uint32_t> cell_of_;     // per particle
  std::vector<std::size_t> cell_start_;    // per cell, plus one end marker
  std::vector<std::uint32_t> order_;       // particle indices sorted by cell
};

}  // namespace molten
