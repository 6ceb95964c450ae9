// The particle heat model against the continuum as the lattice spacing shrinks
// relative to the field's wavelength: the Markdown table of docs/continuum-checks.md.
//
//   molten_heat_study [levels2d] [levels3d]   (default 5 and 3: the coarsest lattice doubled)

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

void print_series(int dimension, HeatScaling scaling, const char* against, double factor,
                  const std::vector<double>& spacing, const std::vector<ContinuumError>& runs, const Series& s) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const double order = i == 0 ? NAN : std::log2(s.rms[i - 1] / s.rms[i]);
    std::printf("| %d-D | %s | %s (%.3g) | %.4f | %zu | %ld | %.3e | %.3e | %.2f |\n", dimension,
                molten::to_string(scaling), against, factor, spacing[i], runs[i].particles, runs[i].steps, s.rms[i],
                s.max[i], order);
  }
  std::printf("| %d-D | %s | %s | | | | fitted order **%.2f** | | |\n", dimension, molten::to_string(scaling), against,
              fitted_order(spacing, s.rms));
}

void study(int dimension, HeatScaling scaling, int levels) {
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
    cc.theta0 = [dimension](const molten::Vec3& s) { return low_modes(s, dimension); };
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
  print_series(dimension, scaling, "k/(sigma m)", 1.0, spacing, runs, nominal);
  if (factor != 1.0) print_series(dimension, scaling, "bulk", factor, spacing, runs, bulk);
}

}  // namespace

int main(int argc, char** argv) {
  const int levels[2] = {argc > 1 ? std::atoi(argv[1]) : 5, argc > 2 ? std::atoi(argv[2]) : 3};
  std::printf("| dim | scaling | continuum D (/ k/(sigma m)) | r_o / L_x | particles | steps | rms error | max error | "
              "order |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int dimension : {2, 3}) {
    for (HeatScaling scaling : {HeatScaling::seed, HeatScaling::dimension, HeatScaling::symmetric}) {
      study(dimension, scaling, levels[dimension - 2]);
    }
  }
}
