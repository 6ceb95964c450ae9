#pragma once
// The continuum heat equation d theta/dt = D lap(theta) (eq. 6.4 divided by
// sigma rho, D = k / (sigma rho)) on a periodic grid, solved exactly in Fourier
// space: each mode q of theta decays as exp(-D |q|^2 t). It is the reference the
// particle heat model (eq. 6.6-6.7) is measured against.

#include <complex>
#include <functional>
#include <span>
#include <vector>

#include <fftw3.h>

#include "core/analysis/grid.hpp"

namespace molten::analysis {

// theta(s) of the fractional position s = (x - lo) / L, period 1 along each grid axis.
using PeriodicField = std::function<double(const Vec3& s)>;

class SpectralHeat {
 public:
  SpectralHeat(const Grid& grid, double diffusivity);
  ~SpectralHeat();
  SpectralHeat(const SpectralHeat&) = delete;
  SpectralHeat& operator=(const SpectralHeat&) = delete;

  // theta at the nodes, in Grid::index order; writable.
  [[nodiscard]] std::span<double> field() { return real_; }
  [[nodiscard]] std::span<const double> field() const { return real_; }
  // Samples theta at the nodes. The spectral solution is exact for the field's
  // trigonometric interpolant: for a few low modes, exact.
  void set(const PeriodicField& theta);
  // Advances the field by t (any t >= 0, in one transform pair).
  void advance(double t);

  [[nodiscard]] const Grid& grid() const { return grid_; }
  [[nodiscard]] double diffusivity() const { return diffusivity_; }
  [[nodiscard]] double time() const { return time_; }

 private:
  Grid grid_;
  double diffusivity_;
  double time_ = 0.0;
  std::vector<double> real_;
  std::vector<std::complex<double>> modes_;  // r2c half spectrum, last grid axis halved
  fftw_plan forward_ = nullptr;
  fftw_plan backward_ = nullptr;
};

}  // namespace molten::analysis
