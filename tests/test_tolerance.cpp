// The tolerance helper itself: other tests rely on it failing when it should.

#include "tolerance.hpp"

namespace molten::testing {
namespace {

TEST(Tolerance, RelativeAboveScaleAbsoluteBelow) {
  EXPECT_DOUBLE_EQ(scaled_error(101.0, 100.0), 0.01);
  EXPECT_DOUBLE_EQ(scaled_error(1e-3, 0.0), 1e-3);         // absolute below the scale
  EXPECT_DOUBLE_EQ(scaled_error(2e-3, 1e-3, 1e-6), 1.0);   // relative above a small scale
}

TEST(Tolerance, PredicateFailsOutsideAndOnNaN) {
  EXPECT_TRUE(near_scaled("a", "b", "t", "s", 1.0 + 1e-13, 1.0, 1e-12, 1.0));
  EXPECT_FALSE(near_scaled("a", "b", "t", "s", 1.0 + 1e-11, 1.0, 1e-12, 1.0));
  EXPECT_FALSE(near_scaled("a", "b", "t", "s", std::nan(""), 1.0, 1e-12, 1.0));
  EXPECT_FALSE(near_scaled("a", "b", "t", "s", INFINITY, 1.0, 1e-12, 1.0));
}

}  // namespace
}  // namespace molten::testing
