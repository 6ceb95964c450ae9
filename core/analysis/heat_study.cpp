// The particle heat model against the continuum as the lattice spacing shrinks
// relative to the field's wavelength: the Markdown table of docs/continuum-checks.md.
//
//   molten_heat_study [levels2d] [levels3d] [dt]
//
// levels: the coarsest lattice and its doublings (default 5 and 4, about 6 min on
// one core); dt: the particle model's step (default 0.02, 1/10 to 1/15 of the heat limit).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "core/analysis/continuum_check.hpp"

namespace {

using molten::HeatScaling;
using namespace molten::analysis;

// Least-squares slope of log(error) against log(spacing).
double fitted_order(const std::vector<double>& spacing, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(spacing.size());
  for (std::size_t i = 0; i < spacing.size(); ++i) {
    const double x = std::log(spacing[i]), y = std::log(error[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Series {
  std::vector<double> rms, max;
};

void print_series(int dimension, HeatScaling scaling, double factor, const std::vector<double>& spacing,
                  const std::vector<ContinuumError>& runs, const Series& s) {
  const char* scaling_name = molten::to_string(scaling);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::printf("| %d-D | %s | %.3g k/(sigma m) | %.4f | %zu | %ld | %.3e | %.3e | ", dimension, scaling_name, factor,
                spacing[i], runs[i].particles, runs[i].steps, s.rms[i], s.max[i]);
    if (i == 0) {
      std::printf("|\n");
    } else {
      std::printf("%.2f |\n", std::log2(s.rms[i - 1] / s.rms[i]));
    }
  }
  std::printf("| %d-D | %s | %.3g k/(sigma m) | fit | | | | | **%.2f** |\n", dimension, scaling_name, factor,
              fitted_order(spacing, s.rms));
}

void study(int dimension, HeatScaling scaling, int levels, double dt) {
  std::vector<double> spacing;
  std::vector<ContinuumError> runs;
  Series nominal, bulk;
  for (int level = 0; level < levels; ++level) {
    const int c = 1 << level;
    ContinuumCase cc;
    cc.dimension = dimension;
    // 3-D: a cube of 4c FCC cells; 2-D: 7c x 4c sheet cells (7 x 4 sqrt(3) r_o, nearly square).
    cc.cells = dimension == 3 ? std::array<int, 3>{4 * c, 4 * c, 4 * c} : std::array<int, 3>{7 * c, 4 * c, 1};
    cc.scaling = scaling;
    cc.dt = dt;
    const double lx = dimension == 3 ? cc.cells[0] * std::sqrt(2.0) : cc.cells[0];
    const double q = 2.0 * std::numbers::pi / lx;
    cc.time = 1.0 / (q * q);  // one e-folding of the fundamental at D = k / (sigma m) = 1
    const ContinuumError e = compare_with_continuum(cc);
    spacing.push_back(1.0 / lx);
    runs.push_back(e);
    nominal.rms.push_back(e.nominal.rms), nominal.max.push_back(e.nominal.max);
    bulk.rms.push_back(e.bulk.rms), bulk.max.push_back(e.bulk.max);
  }
  const double factor = bulk_diffusivity_factor(scaling, dimension);
  print_series(dimension, scaling, 1.0, spacing, runs, nominal);
  if (factor != 1.0) print_series(dimension, scaling, factor, spacing, runs, bulk);
}

}  // namespace

int main(int argc, char** argv) {
  const int levels[2] = {argc > 1 ? std::atoi(argv[1]) : 5, argc > 2 ? std::atoi(argv[2]) : 4};
  const double dt = argc > 3 ? std::atof(argv[3]) : 0.02;
  if (levels[0] < 2 || levels[1] < 2) {
    std::fprintf(stderr, "molten_heat_study: a convergence order needs at least 2 levels per dimension\n");
    return 2;
  }
  std::printf("| dim | scaling | continuum D | r_o / L_x | particles | steps | rms error | max error | order |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int dimension : {2, 3}) {
    for (HeatScaling scaling : {HeatScaling::seed, HeatScaling::dimension, HeatScaling::symmetric}) {
      study(dimension, scaling, levels[dimension - 2], dt);
    }
  }
}
