// n_i statistics and heat-rate noise of the seed's full-strength heat sum
// against the smooth w(r)-weighted one, in warm FCC blocks: the table of
// docs/model.md ("The heat sum's neighbourhood").
//
//   molten_heat_noise [cells] [samples]
//
// cells: the periodic block's unit cells per side (default 8, 2048 particles);
// samples: independent displaced configurations per row (default 10).

#include <cstdio>
#include <cstdlib>

#include "core/analysis/heat_noise.hpp"

int main(int argc, char** argv) {
  using namespace molten::analysis;
  HeatNoiseSettings settings;
  settings.cells = argc > 1 ? std::atoi(argv[1]) : 8;
  settings.samples = argc > 2 ? std::atoi(argv[2]) : 10;
  if (settings.cells < 3 || settings.samples < 1) {
    std::fprintf(stderr, "usage: molten_heat_noise [cells >= 3] [samples >= 1]\n");
    return 2;
  }
  std::printf("| r_b | RMS displacement | heat sum | n_i mean | n_i std | n_i min-max | rate noise |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const double r_b : {1.7320508075688772, 1.3}) {
    for (const double d : {0.01, 0.03, 0.06, 0.1}) {
      settings.r_b = r_b;
      settings.displacement = d;
      const HeatNoise n = measure_heat_noise(settings);
      for (const auto& [name, s] : {std::pair{"full", n.full}, std::pair{"smooth", n.smooth}}) {
        std::printf("| %.3f | %.3f | %s | %.2f | %.3f | %.2f-%.2f | %.4f |\n", r_b, n.rms_displacement, name, s.n_mean,
                    s.n_std, s.n_min, s.n_max, s.rate_noise);
      }
    }
  }
  return 0;
}
