#pragma once
// Verlet neighbour lists built from a cell grid.
//
// Full lists: particle i lists every j with |x_j - x_i| < cutoff + skin, so all
// of i's sums are written by the one thread that owns i, and results do not
// depend on the thread count. Storage is CSR: offsets (N + 1, 64-bit) and
// neighbour indices (32-bit), in cell-scan order, which is deterministic, and
// one byte per row saying whether it may need a periodic image (wraps()).
// Kernels see the list only through count(i) / neighbour(i, k) and the raw
// row pointers behind them, which may be read kRowOverread entries past a
// row's end.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.hpp"
#include "cell_grid.hpp"
#include "particle_store.hpp"
#include "uninitialised_allocator.hpp"

namespace molten {

struct NeighbourSettings {
  double skin = 0.2;          // list range = cutoff + skin; rebuilt once any particle moved skin/2
  int reorder_every = 10;     // sort the store along the cell grid every K builds (0: never)
};

class NeighbourList {
 public:
  NeighbourList() = default;
  NeighbourList(double cutoff, NeighbourSettings settings);

  // True when any particle has moved more than skin/2 (raw, no image) since the
  // last build, when the particle count changed, or before the first build.
  [[nodiscard]] bool needs_rebuild(const ParticleStore& store) const;
  // Wraps positions into the periodic box, reorders the store every
  // reorder_every builds (ids survive), then builds the lists. Parallel (OpenMP).
  void build(ParticleStore& store, const Box& box);
  // build() if needs_rebuild(); returns whether it rebuilt.
  bool update(ParticleStore& store, const Box& box);
  // Rebuilds the lists exactly as they were after the last build of a run being
  // resumed: from the positions at that build, with no wrapping or reordering.
  void restore(const ParticleStore& store, const Box& box, std::vector<double> x0, std::vector<double> y0,
               std::vector<double> z0, long builds);

  // Positions at the last build (what a checkpoint must keep to resume bitwise).
  [[nodiscard]] const std::vector<double>& built_x() const { return x0_; }
  [[nodiscard]] const std::vector<double>& built_y() const { return y0_; }
  [[nodiscard]] const std::vector<double>& built_z() const { return z0_; }

  [[nodiscard]] std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  [[nodiscard]] std::uint32_t count(std::size_t i) const {
    return static_cast<std::uint32_t>(offsets_[i + 1] - offsets_[i]);
  }
  [[nodiscard]] std::uint32_t neighbour(std::size_t i, std::uint32_t k) const { return indices_[offsets_[i] + k]; }
  // Entries past a row's count(i) that may be read: they hold particle
  // indices (the next rows', then zeros after the last), so a kernel may load
  // a whole block of pairs at a row's end and mask off the lanes past it.
  static constexpr std::size_t kRowOverread = 8;
  [[nodiscard]] const std::uint32_t* row(std::size_t i) const { return indices_.data() + offsets_[i]; }
  [[nodiscard]] std::size_t pair_entries() const { return offsets_.empty() ? 0 : offsets_.back(); }
  // False only when every pair of row i keeps a zero minimum-image shift
  // until the next build, as long as particles move continuously between
  // builds (i is more than the range from every periodic face at the build),
  // so a kernel may take x_j - x_i as it is, bitwise the same.
  [[nodiscard]] bool wraps(std::size_t i) const { return wraps_[i] != 0; }

  [[nodiscard]] double cutoff() const { return cutoff_; }
  [[nodiscard]] double range() const { return cutoff_ + settings_.skin; }
  [[nodiscard]] const NeighbourSettings& settings() const { return settings_; }
  [[nodiscard]] long builds() const { return builds_; }
  [[nodiscard]] const CellGrid& grid() const { return grid_; }
  // Bytes held by the lists and the grid.
  [[nodiscard]] std::size_t bytes() const;

 private:
  // Grid and lists from these positions (the store's, or saved ones).
  void build_lists(const double* x, const double* y, const double* z, std::size_t n, const ParticleId* ids,
                   const Box& box);

  double cutoff_ = 0.0;
  NeighbourSettings settings_;
  long builds_ = 0;
  CellGrid grid_;
  std::vector<std::size_t> offsets_;
  // Grows without a zero-fill: build_lists' scan (thread 0's rows that stay
  // in place) and its parallel copy (all other rows) write every entry, and
  // the build zeroes the kRowOverread entries past the last row.
  std::vector<std::uint32_t, UninitialisedAllocator<std::uint32_t>> indices_;
  std::vector<std::uint8_t> wraps_;    // per row: i near a periodic face at the build, or every row (wraps())
  std::vector<double> x0_, y0_, z0_;   // positions at the last build
};

}  // namespace molten
