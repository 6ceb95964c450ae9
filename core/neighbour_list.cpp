#include "neighbour_list.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace molten {

NeighbourList::NeighbourList(double cutoff, NeighbourSettings settings) : cutoff_(cutoff), settings_(settings) {
  if (!(cutoff > 0.0)) throw std::invalid_argument("neighbour list: cutoff must be positive");
  if (!(settings.skin >= 0.0)) throw std::invalid_argument("neighbour list: skin must be >= 0");
  if (settings.reorder_every < 0) throw std::invalid_argument("neighbour list: reorder_every must be >= 0");
}

bool NeighbourList::needs_rebuild(const ParticleStore& store, const Box& box) const {
  const std::size_t n = store.size();
  if (builds_ == 0 || n != x0_.size()) return true;
  const double limit2 = 0.25 * settings_.skin * settings_.skin;
  const double L[3] = {box.image_length(0), box.image_length(1), box.image_length(2)};
  const double iL[3] = {box.inverse_image_length(0), box.inverse_image_length(1), box.inverse_image_length(2)};
  const double *x = store.x.data(), *y = store.y.data(), *z = store.z.data();
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved)
  for (std::size_t i = 0; i < n; ++i) {
    double dx = x[i] - x0_[i], dy = y[i] - y0_[i], dz = z[i] - z0_[i];
    dx -= L[0] * std::nearbyint(dx * iL[0]);
    dy -= L[1] * std::nearbyint(dy * iL[1]);
    dz -= L[2] * std::nearbyint(dz * iL[2]);
    // A NaN displacement compares false and so is left to the integrator's check.
    moved |= static_cast<int>(dx * dx + dy * dy + dz * dz > limit2);
  }
  return moved != 0;
}

bool NeighbourList::update(ParticleStore& store, const Box& box) {
  if (!needs_rebuild(store, box)) return false;
  build(store, box);
  return true;
}

void NeighbourList::build(ParticleStore& store, const Box& box) {
  box.require_minimum_image(range());
  const std::size_t n = store.size();
  if (n > UINT32_MAX) throw std::length_error("neighbour list: more than 2^32 - 1 particles");
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic(a)) continue;
    double* c = a == 0 ? store.x.data() : a == 1 ? store.y.data() : store.z.data();
    for (std::size_t i = 0; i < n; ++i) c[i] = box.wrap(c[i], a);
  }

  if (settings_.reorder_every > 0 && builds_ % settings_.reorder_every == 0) {
    grid_.build(store.x.data(), store.y.data(), store.z.data(), n, store.id.data(), box, range());
    store.permute(grid_.cell_order());
  }
  build_lists(store.x.data(), store.y.data(), store.z.data(), n, store.id.data(), box);
  x0_.assign(store.x.begin(), store.x.end());
  y0_.assign(store.y.begin(), store.y.end());
  z0_.assign(store.z.begin(), store.z.end());
  ++builds_;
}

void NeighbourList::restore(const ParticleStore& store, const Box& box, std::vector<double> x0,
                            std::vector<double> y0, std::vector<double> z0, long builds) {
  const std::size_t n = store.size();
  if (x0.size() != n || y0.size() != n || z0.size() != n) {
    throw std::invalid_argument("neighbour list: saved positions do not match the particle count");
  }
  box.require_minimum_image(range());
  build_lists(x0.data(), y0.data(), z0.data(), n, store.id.data(), box);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  z0_ = std::move(z0);
  builds_ = builds;
}

void NeighbourList::build_lists(const double* x, const double* y, const double* z, std::size_t n,
                                const ParticleId* ids, const Box& box) {
  grid_.build(x, y, z, n, ids, box, range());
  const double range2 = range() * range();
  const double L[3] = {box.image_length(0), box.image_length(1), box.image_length(2)};
  const double iL[3] = {box.inverse_image_length(0), box.inverse_image_length(1), box.inverse_image_length(2)};

  // Visits i's candidates in stencil order, ascending index within a cell; the
  // same order in the counting and the filling pass.
  auto scan = [&](std::size_t i, auto&& emit) {
    std::array<std::uint32_t, 27> cells;
    const int nc = grid_.stencil(grid_.cell_of(i), cells);
    for (int s = 0; s < nc; ++s) {
      for (const std::uint32_t* p = grid_.begin(cells[s]); p != grid_.end(cells[s]); ++p) {
        const std::uint32_t j = *p;
        if (j == i) continue;
        double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
        dx -= L[0] * std::nearbyint(dx * iL[0]);
        dy -= L[1] * std::nearbyint(dy * iL[1]);
        dz -= L[2] * std::nearbyint(dz * iL[2]);
        if (dx * dx + dy * dy + dz * dz < range2) emit(j);
      }
    }
  };

  offsets_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    scan(i, [&c](std::uint32_t) { ++c; });
    offsets_[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t* out = indices_.data() + offsets_[i];
    scan(i, [&out](std::uint32_t j) { *out++ = j; });
  }
}

std::size_t NeighbourList::bytes() const {
  return grid_.bytes() + offsets_.capacity() * sizeof(std::size_t) + indices_.capacity() * sizeof(std::uint32_t) +
         (x0_.capacity() + y0_.capacity() + z0_.capacity()) * sizeof(double);
}

}  // namespace molten
