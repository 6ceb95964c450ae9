#include "kernels/parallel/pair_kernel.hpp"

#include <cmath>

namespace molten::parallel {

void count_neighbours(const pair::Constants& c, const Box& box, const NeighbourList& list, ParticleStore& s) {
  const std::size_t n = s.size();
  const double *x = s.x.data(), *y = s.y.data(), *z = s.z.data();
  double* n_nb = s.n_neighbours.data();
  const double Lx = box.image_length(0), Ly = box.image_length(1), Lz = box.image_length(2);
  const double iLx = box.inverse_image_length(0), iLy = box.inverse_image_length(1),
               iLz = box.inverse_image_length(2);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t* row = list.row(i);
    const std::uint32_t count = list.count(i);
    double members = 0.0;
#pragma omp simd simdlen(kLanes) reduction(+ : members)
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t j = row[k];
      double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      dx -= Lx * std::nearbyint(dx * iLx);
      dy -= Ly * std::nearbyint(dy * iLy);
      dz -= Lz * std::nearbyint(dz * iLz);
      members += dx * dx + dy * dy + dz * dz < c.geometry.cutoff2 ? 1.0 : 0.0;
    }
    n_nb[i] = members;
  }
}

}  // namespace molten::parallel

#include "kernels/parallel/kernel_table.hpp"

namespace molten::parallel {

namespace {

template <bool Force, bool Heat, bool Damping>
KernelFn by_validity(KernelFeatures f) {
  switch (f.validity) {
    case Validity::error: return find_in_slice<Force, Heat, Damping, Validity::error>(f);
    case Validity::clamp: return find_in_slice<Force, Heat, Damping, Validity::clamp>(f);
    case Validity::gas: return find_in_slice<Force, Heat, Damping, Validity::gas>(f);
  }
  return nullptr;
}

}  // namespace

KernelFn find_kernel(KernelFeatures f) {
  if (!f.force) return f.heat ? find_in_slice<false, true, false, Validity::error>(f) : nullptr;
  if (f.heat) return f.damping ? by_validity<true, true, true>(f) : by_validity<true, true, false>(f);
  return f.damping ? by_validity<true, false, true>(f) : by_validity<true, false, false>(f);
}

}  // namespace molten::parallel
