#include "core/analysis/grid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace molten::analysis {

Grid Grid::over(const Box& box, std::array<int, 3> nodes, int dimension) {
  if (dimension != 2 && dimension != 3) throw std::invalid_argument("grid: dimension must be 2 or 3");
  if (dimension == 2) nodes[2] = 1;
  for (int a = 0; a < dimension; ++a) {
    if (!box.periodic(a)) throw std::invalid_argument("grid: the box must be periodic along axis " + std::to_string(a));
    if (nodes[a] < 1) throw std::invalid_argument("grid: node counts must be >= 1");
  }
  Grid g;
  g.dimension = dimension;
  g.n = nodes;
  g.lo = box.lo();
  g.lengths = box.lengths();
  return g;
}

Vec3 Grid::node(int i, int j, int k) const {
  return lo + Vec3(i * spacing(0), j * spacing(1), dimension == 3 ? k * spacing(2) : 0.0);
}

CicStencil cic_stencil(const Grid& grid, const Vec3& p) {
  std::array<std::array<int, 2>, 3> at{};
  std::array<std::array<double, 2>, 3> w{};
  for (int a = 0; a < 3; ++a) {
    if (a >= grid.dimension) {
      at[a] = {0, 0};
      w[a] = {1.0, 0.0};
      continue;
    }
    const int n = grid.n[a];
    double t = (p[a] - grid.lo[a]) / grid.spacing(a);
    t -= n * std::floor(t / n);
    const double cell = std::floor(t);
    const double f = t - cell;
    const int i = static_cast<int>(cell) % n;  // t may round up to exactly n
    at[a] = {i, (i + 1) % n};
    w[a] = {1.0 - f, f};
  }
  CicStencil s;
  const int nz = grid.dimension == 3 ? 2 : 1;
  for (int dx = 0; dx < 2; ++dx) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dz = 0; dz < nz; ++dz) {
        s.node[s.count] = grid.index(at[0][dx], at[1][dy], at[2][dz]);
        s.weight[s.count] = w[0][dx] * w[1][dy] * w[2][dz];
        ++s.count;
      }
    }
  }
  return s;
}

std::vector<double> sample_to_grid(const Grid& grid, const ParticleStore& store, std::span<const double> values) {
  if (values.size() != store.size()) throw std::invalid_argument("sample_to_grid: one value per particle needed");
  std::vector<double> sum(grid.size(), 0.0), weight(grid.size(), 0.0);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const CicStencil s = cic_stencil(grid, store.position(i));
    for (int c = 0; c < s.count; ++c) {
      sum[s.node[c]] += s.weight[c] * values[i];
      weight[s.node[c]] += s.weight[c];
    }
  }
  for (std::size_t g = 0; g < sum.size(); ++g) {
    if (!(weight[g] > 0.0)) {
      throw std::invalid_argument("sample_to_grid: node " + std::to_string(g) +
                                  " received no particle; use a coarser grid");
    }
    sum[g] /= weight[g];
  }
  return sum;
}

std::vector<double> interpolate_to_particles(const Grid& grid, std::span<const double> field,
                                             const ParticleStore& store) {
  if (field.size() != grid.size()) throw std::invalid_argument("interpolate_to_particles: field does not fit the grid");
  std::vector<double> out(store.size(), 0.0);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const CicStencil s = cic_stencil(grid, store.position(i));
    for (int c = 0; c < s.count; ++c) out[i] += s.weight[c] * field[s.node[c]];
  }
  return out;
}

}  // namespace molten::analysis
