#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace molten {

void CellGrid::build(const ParticleStore& store, const Box& box, double min_cell_size) {
  build(store.x.data(), store.y.data(), store.z.data(), store.size(), store.id.data(), box, min_cell_size);
}

void CellGrid::build(const double* x, const double* y, const double* z, std::size_t n, const ParticleId* ids,
                     const Box& box, double min_cell_size) {
  if (!(min_cell_size > 0.0)) throw std::invalid_argument("cell grid: cell size must be positive");
  const double* pos[3] = {x, y, z};

  Vec3 lo = box.lo(), hi = box.hi();
  for (int a = 0; a < 3; ++a) {
    periodic_[a] = box.periodic(a);
    if (periodic_[a]) continue;
    double mn = n ? pos[a][0] : 0.0, mx = mn;
    for (std::size_t i = 0; i < n; ++i) {
      mn = std::min(mn, pos[a][i]);
      mx = std::max(mx, pos[a][i]);
    }
    lo[a] = mn;
    hi[a] = mx;
  }
  // The first non-finite coordinate, in particle order, whatever the thread count.
  std::size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]))) bad = std::min(bad, i);
  }
  if (bad < n) {
    const int a = !std::isfinite(x[bad]) ? 0 : !std::isfinite(y[bad]) ? 1 : 2;
    const ParticleId who = ids != nullptr ? ids[bad] : static_cast<ParticleId>(bad);
    throw std::runtime_error("cell grid: particle id " + std::to_string(who) + " has a non-finite " + "xyz"[a] +
                             " coordinate");
  }

  // Widen cells until the grid fits the O(N) cap.
  const double cap = static_cast<double>(max_cells_per_particle * n + 8);
  double cell = min_cell_size;
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) total *= std::max(1.0, std::floor((hi[a] - lo[a]) / cell));
    if (total <= cap) break;
    cell *= std::max(1.01, std::cbrt(total / cap));
  }
  for (int a = 0; a < 3; ++a) {
    const double extent = hi[a] - lo[a];
    dims_[a] = static_cast<int>(std::max(1.0, std::floor(extent / cell)));
    // Cells tile the extent exactly; each is still at least `cell` wide.
    inv_cell_[a] = extent > 0.0 ? dims_[a] / extent : 0.0;
    origin_[a] = lo[a];
  }

  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    for (int a = 2; a >= 0; --a) {
      const long k = static_cast<long>(std::floor((pos[a][i] - origin_[a]) * inv_cell_[a]));
      c = c * dims_[a] + static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(dims_[a] - 1)));
    }
    cell_of_[i] = static_cast<std::uint32_t>(c);
  }
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  // Counting sort, stable: each cell lists its particles in ascending index order.
  order_.resize(n);
  std::vector<std::size_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

int CellGrid::stencil(std::uint32_t c, std::array<std::uint32_t, 27>& out) const {
  const int cx = static_cast<int>(c % dims_[0]);
  const int cy = static_cast<int>(c / dims_[0] % dims_[1]);
  const int cz = static_cast<int>(c / (static_cast<std::size_t>(dims_[0]) * dims_[1]));
  const int centre[3] = {cx, cy, cz};
  int count = 0;
  // A cell away from the grid's faces (so at least 3 cells along each axis):
  // no wrap, no duplicate, and the loop order below is ascending already.
  // Most cells of a large grid, and no sort (the sort was 8 % of a list build).
  if (cx >= 1 && cx + 1 < dims_[0] && cy >= 1 && cy + 1 < dims_[1] && cz >= 1 && cz + 1 < dims_[2]) {
    const std::size_t row = static_cast<std::size_t>(dims_[0]), plane = row * static_cast<std::size_t>(dims_[1]);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::size_t mid = c + static_cast<std::size_t>(dz) * plane + static_cast<std::size_t>(dy) * row;
        for (int dx = -1; dx <= 1; ++dx) out[count++] = static_cast<std::uint32_t>(mid + static_cast<std::size_t>(dx));
      }
    }
    return count;
  }
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        int k[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          k[a] = centre[a] + d[a];
          if (periodic_[a]) {
            k[a] = (k[a] + dims_[a]) % dims_[a];
          } else if (k[a] < 0 || k[a] >= dims_[a]) {
            inside = false;
          }
        }
        if (!inside) continue;
        out[count++] = static_cast<std::uint32_t>((static_cast<std::size_t>(k[2]) * dims_[1] + k[1]) * dims_[0] + k[0]);
      }
    }
  }
  std::sort(out.begin(), out.begin() + count);
  return static_cast<int>(std::unique(out.begin(), out.begin() + count) - out.begin());
}

std::size_t CellGrid::bytes() const {
  return cell_of_.capacity() * sizeof(std::uint32_t) + cell_start_.capacity() * sizeof(std::size_t) +
         order_.capacity() * sizeof(std::uint32_t);
}

}  // namespace molten
