// The long-run NVE drift study (core/analysis/nve_drift_study.cpp) in short:
// 1e5 steps of the 108-particle crystal at 0.25 of the mechanical estimate
// (docs/tradeoff.md, "Stability at the extremes").

#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/nve_drift.hpp"

namespace molten {
namespace {

TEST(NveDrift, HundredThousandStepsStayWithinTheStatedBound) {
  analysis::NveDriftSettings settings;
  settings.steps = 100'000;
  const analysis::NveDrift r = analysis::measure_nve_drift(settings);
  // Measured: drift 1.46e-6 e_o per particle per unit time, max |E - E0| / N
  // 1.9e-3 e_o over t = 1379 (the 1e6-step run: 1.38e-6 and 1.9e-2). At 0.5
  // of the estimate the drift is 10 times larger and fails the first bound.
  EXPECT_EQ(r.particles, 108u);
  EXPECT_LT(std::abs(r.drift_rate), 5e-6);
  EXPECT_LT(r.max_deviation, 5e-3);
}

}  // namespace
}  // namespace molten
