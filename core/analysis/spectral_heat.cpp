#include "core/analysis/spectral_heat.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace molten::analysis {

SpectralHeat::SpectralHeat(const Grid& grid, double diffusivity)
    : grid_(grid), diffusivity_(diffusivity), real_(grid.size(), 0.0) {
  if (!(diffusivity >= 0.0)) throw std::invalid_argument("spectral heat: diffusivity must be >= 0");
  const int d = grid.dimension;
  const int last = grid.n[d - 1];
  modes_.resize(grid.size() / static_cast<std::size_t>(last) * static_cast<std::size_t>(last / 2 + 1));
  auto* c = reinterpret_cast<fftw_complex*>(modes_.data());  // layout-compatible (FFTW manual 4.1.1)
  // FFTW_ESTIMATE plans without touching the arrays.
  forward_ = fftw_plan_dft_r2c(d, grid.n.data(), real_.data(), c, FFTW_ESTIMATE);
  backward_ = fftw_plan_dft_c2r(d, grid.n.data(), c, real_.data(), FFTW_ESTIMATE);
  if (forward_ == nullptr || backward_ == nullptr) throw std::runtime_error("spectral heat: FFTW could not plan");
}

SpectralHeat::~SpectralHeat() {
  fftw_destroy_plan(forward_);
  fftw_destroy_plan(backward_);
}

void SpectralHeat::set(const PeriodicField& theta) {
  const int nz = grid_.n[2];
  for (int i = 0; i < grid_.n[0]; ++i) {
    for (int j = 0; j < grid_.n[1]; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vec3 s(double(i) / grid_.n[0], double(j) / grid_.n[1], double(k) / nz);
        real_[grid_.index(i, j, k)] = theta(s);
      }
    }
  }
  time_ = 0.0;
}

void SpectralHeat::advance(double t) {
  if (!(t >= 0.0)) throw std::invalid_argument("spectral heat: time step must be >= 0");
  fftw_execute(forward_);
  const int d = grid_.dimension;
  // The half-spectrum's shape: the last grid axis keeps n/2 + 1 wave numbers.
  std::array<int, 3> shape{grid_.n[0], grid_.n[1], 1};
  shape[d - 1] = grid_.n[d - 1] / 2 + 1;
  const double scale = 1.0 / static_cast<double>(grid_.size());  // FFTW's transforms are unnormalised
  std::size_t at = 0;
  for (int i = 0; i < shape[0]; ++i) {
    for (int j = 0; j < shape[1]; ++j) {
      for (int k = 0; k < shape[2]; ++k, ++at) {
        const std::array<int, 3> m{i, j, k};
        double q2 = 0.0;
        for (int a = 0; a < d; ++a) {
          const int w = a == d - 1 ? m[a] : wave_number(m[a], grid_.n[a]);
          const double q = 2.0 * std::numbers::pi * w / grid_.lengths[a];
          q2 += q * q;
        }
        modes_[at] *= scale * std::exp(-diffusivity_ * q2 * t);
      }
    }
  }
  fftw_execute(backward_);
  time_ += t;
}

}  // namespace molten::analysis
