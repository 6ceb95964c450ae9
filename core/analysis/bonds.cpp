#include "core/analysis/bonds.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "core/cell_grid.hpp"

namespace molten::analysis {

std::vector<Bond> bonds_within(const ParticleStore& store, const Box& box, double radius) {
  if (!(radius > 0.0)) throw std::invalid_argument("bonds_within: radius must be positive");
  box.require_minimum_image(radius);
  // The cell grid wants positions wrapped into the periodic box.
  const std::size_t n = store.size();
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = box.wrap(store.x[i], 0), y[i] = box.wrap(store.y[i], 1), z[i] = box.wrap(store.z[i], 2);
  }
  CellGrid grid;
  grid.build(x.data(), y.data(), z.data(), n, store.id.data(), box, radius);
  const double r2 = radius * radius;
  std::vector<Bond> bonds;
  std::array<std::uint32_t, 27> cells{};
  for (std::size_t i = 0; i < n; ++i) {
    const int count = grid.stencil(grid.cell_of(i), cells);
    for (int c = 0; c < count; ++c) {
      for (const std::uint32_t* j = grid.begin(cells[c]); j != grid.end(cells[c]); ++j) {
        if (*j <= i) continue;
        const Vec3 d = box.minimum_image(Vec3(x[*j] - x[i], y[*j] - y[i], z[*j] - z[i]));
        if (d.squaredNorm() < r2) bonds.push_back({store.id[i], store.id[*j]});
      }
    }
  }
  return bonds;
}

std::vector<double> bond_fraction(std::span<const Bond> initial, const ParticleStore& current, const Box& box,
                                  double radius) {
  std::unordered_map<ParticleId, std::size_t> index;
  index.reserve(current.size());
  for (std::size_t i = 0; i < current.size(); ++i) index.emplace(current.id[i], i);
  std::vector<double> kept(current.size(), 0.0), total(current.size(), 0.0);
  const double r2 = radius * radius;
  for (const Bond& b : initial) {
    const auto ia = index.find(b.a), ib = index.find(b.b);
    const bool a_here = ia != index.end(), b_here = ib != index.end();
    if (a_here) total[ia->second] += 1.0;
    if (b_here) total[ib->second] += 1.0;
    if (!a_here || !b_here) continue;
    if (box.minimum_image(current.position(ib->second) - current.position(ia->second)).squaredNorm() < r2) {
      kept[ia->second] += 1.0;
      kept[ib->second] += 1.0;
    }
  }
  for (std::size_t i = 0; i < kept.size(); ++i) kept[i] = total[i] > 0.0 ? kept[i] / total[i] : 1.0;
  return kept;
}

std::vector<double> bond_fraction(const ParticleStore& initial, const ParticleStore& current, const Box& box,
                                  double radius) {
  return bond_fraction(bonds_within(initial, box, radius), current, box, radius);
}

}  // namespace molten::analysis
