#pragma once
// Magnitude-scaled comparison, as OpenMM's tests do: |a - b| / max(|b|, scale).
// `scale` is the size below which an absolute error is what matters (forces and
// heat rates of order one in the model's units e_o = r_o = m = sigma = 1).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace molten::testing {

inline double scaled_error(double a, double b, double scale = 1.0) {
  return std::abs(a - b) / std::max(std::abs(b), scale);
}

inline ::testing::AssertionResult near_scaled(const char* a_expr, const char* b_expr, const char*, const char*,
                                              double a, double b, double tolerance, double scale) {
  const double err = scaled_error(a, b, scale);
  if (err <= tolerance && std::isfinite(a) == std::isfinite(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a_expr << " = " << a << " vs " << b_expr << " = " << b
                                       << ": scaled error " << err << " > " << tolerance;
}

}  // namespace molten::testing

// EXPECT_NEAR_SCALED(actual, expected, tolerance, scale)
#define EXPECT_NEAR_SCALED(a, b, tol, scale) EXPECT_PRED_FORMAT4(::molten::testing::near_scaled, a, b, tol, scale)
