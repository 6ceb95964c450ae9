#include "core/analysis/structure_factor.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <fftw3.h>

namespace molten::analysis {
namespace {

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(x) / x; }

}  // namespace

double structure_factor(const ParticleStore& store, const Vec3& q) {
  double re = 0.0, im = 0.0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    const double phase = q.dot(store.position(i));
    re += std::cos(phase);
    im += std::sin(phase);
  }
  return (re * re + im * im) / static_cast<double>(store.size());
}

GridStructureFactor::GridStructureFactor(const ParticleStore& store, const Grid& grid) : grid_(grid) {
  if (store.empty()) throw std::invalid_argument("structure factor: no particles");
  std::vector<double> density(grid.size(), 0.0);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const CicStencil s = cic_stencil(grid, store.position(i));
    for (int c = 0; c < s.count; ++c) density[s.node[c]] += s.weight[c];
  }
  const int d = grid.dimension;
  shape_ = {grid.n[0], grid.n[1], 1};
  shape_[d - 1] = grid.n[d - 1] / 2 + 1;
  std::vector<std::complex<double>> rho(static_cast<std::size_t>(shape_[0]) * static_cast<std::size_t>(shape_[1]) *
                                        static_cast<std::size_t>(shape_[2]));
  fftw_plan plan = fftw_plan_dft_r2c(d, grid.n.data(), density.data(), reinterpret_cast<fftw_complex*>(rho.data()),
                                     FFTW_ESTIMATE);
  if (plan == nullptr) throw std::runtime_error("structure factor: FFTW could not plan");
  fftw_execute(plan);
  fftw_destroy_plan(plan);

  s_.resize(rho.size());
  const double n_particles = static_cast<double>(store.size());
  std::size_t at = 0;
  for (int i = 0; i < shape_[0]; ++i) {
    for (int j = 0; j < shape_[1]; ++j) {
      for (int k = 0; k < shape_[2]; ++k, ++at) {
        // Cloud-in-cell multiplies each mode by the window W = prod sinc^2(pi m / n).
        const std::array<int, 3> m{i, j, k};
        double window = 1.0;
        for (int a = 0; a < d; ++a) {
          window *= std::pow(sinc(std::numbers::pi * wave_number(m[a], grid.n[a]) / grid.n[a]), 2);
        }
        s_[at] = std::norm(rho[at] / window) / n_particles;
      }
    }
  }
}

double GridStructureFactor::at(std::array<int, 3> m) const {
  const int d = grid_.dimension;
  if (d == 2) m[2] = 0;
  // S(-q) = S(q): bring the halved axis to m >= 0.
  if (m[d - 1] < 0) {
    for (int a = 0; a < d; ++a) m[a] = -m[a];
  }
  std::array<int, 3> idx{0, 0, 0};
  for (int a = 0; a < d; ++a) {
    const int n = grid_.n[a];
    if (2 * std::abs(m[a]) > n) throw std::invalid_argument("structure factor: wave number beyond the grid's Nyquist");
    idx[a] = a == d - 1 ? m[a] : (m[a] % n + n) % n;
  }
  const std::size_t at = (static_cast<std::size_t>(idx[0]) * static_cast<std::size_t>(shape_[1]) +
                          static_cast<std::size_t>(idx[1])) *
                             static_cast<std::size_t>(shape_[2]) +
                         static_cast<std::size_t>(idx[2]);
  return s_[at];
}

std::vector<Vec3> bragg_vectors(LatticeKind kind, double spacing) {
  const double tau = 2.0 * std::numbers::pi;
  switch (kind) {
    case LatticeKind::fcc: {
      const double g = tau / (std::sqrt(2.0) * spacing);
      return {g * Vec3(1, 1, 1),  g * Vec3(1, 1, -1), g * Vec3(1, -1, 1), g * Vec3(-1, 1, 1),
              g * Vec3(2, 0, 0),  g * Vec3(0, 2, 0),  g * Vec3(0, 0, 2)};
    }
    case LatticeKind::hex_sheet: {
      const Vec3 g(tau / spacing, tau / (std::sqrt(3.0) * spacing), 0.0);
      return {g.cwiseProduct(Vec3(0, 2, 0)), g.cwiseProduct(Vec3(1, 1, 0)), g.cwiseProduct(Vec3(1, -1, 0))};
    }
    case LatticeKind::hcp: {
      const Vec3 g(tau / spacing, tau / (std::sqrt(3.0) * spacing), tau / (std::sqrt(8.0 / 3.0) * spacing));
      return {g.cwiseProduct(Vec3(0, 0, 2)), g.cwiseProduct(Vec3(2, 0, 0)), g.cwiseProduct(Vec3(1, 3, 0)),
              g.cwiseProduct(Vec3(1, -3, 0))};
    }
  }
  throw std::invalid_argument("bragg_vectors: unknown lattice kind");
}

double crystallinity(const ParticleStore& store, LatticeKind kind, double spacing) {
  if (store.empty()) return 0.0;
  const std::vector<Vec3> qs = bragg_vectors(kind, spacing);
  double sum = 0.0;
  for (const Vec3& q : qs) sum += structure_factor(store, q);
  return sum / (static_cast<double>(qs.size()) * static_cast<double>(store.size()));
}

}  // namespace molten::analysis
