#include "kernels/parallel/pair_kernel_impl.hpp"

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
#pragma omp simd reduction(+ : members)
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t j = row[k];
      double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      dx -= Lx * std::nearbyint(dx * iLx);
      dy -= Ly * std::nearbyint(dy * iLy);
      dz -= Lz * std::nearbyint(dz * iLz);
      members += dx * dx + dy * dy + dz * dz < c.cutoff2 ? 1.0 : 0.0;
    }
    n_nb[i] = members;
  }
}

}  // namespace molten::parallel

#include "kernels/parallel/kernel_table.hpp"

namespace molten::parallel {

KernelFn find_kernel(KernelFeatures f) {
  if (f.force && f.heat) return f.damping ? find_force_heat_damping_kernel(f) : find_force_heat_kernel(f);
  if (f.force) return f.damping ? find_force_damping_kernel(f) : find_force_kernel(f);
  if (f.heat) return find_heat_kernel(f);
  return nullptr;
}

}  // namespace molten::parallel
