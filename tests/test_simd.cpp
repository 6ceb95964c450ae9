// simd::Vec against the scalar arithmetic it stands in for: the transpose, the
// tail mask, and the pair formulas at R = Vec against R = double.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/random.hpp"
#include "kernels/pair_formulas.hpp"
#include "kernels/simd/vec.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using V = simd::Vec<4>;
using testing::scaled_error;

TEST(Simd, LoadTransposedReadsEachRecordIntoItsLane) {
  std::vector<double> records(4 * 10);
  for (std::size_t k = 0; k < records.size(); ++k) records[k] = static_cast<double>(k);
  const std::uint32_t j[4] = {7, 0, 3, 3};
  V a, b, c, d;
  simd::load_transposed(records.data(), j, a, b, c, d);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(a.v[l], 4.0 * j[l]) << "lane " << l;
    EXPECT_EQ(b.v[l], 4.0 * j[l] + 1) << "lane " << l;
    EXPECT_EQ(c.v[l], 4.0 * j[l] + 2) << "lane " << l;
    EXPECT_EQ(d.v[l], 4.0 * j[l] + 3) << "lane " << l;
  }
}

TEST(Simd, FirstLanesAndSelectMaskTheTail) {
  for (std::uint32_t live = 0; live <= 4; ++live) {
    const V picked = simd::select(simd::first_lanes<4>(live), V(1.0), V(0.0));
    EXPECT_EQ(simd::horizontal_sum(picked), static_cast<double>(live));
    for (int l = 0; l < 4; ++l) EXPECT_EQ(picked.v[l], l < static_cast<int>(live) ? 1.0 : 0.0);
  }
}

// The largest scaled difference between the pair terms at R = Vec and at R =
// double, over random pairs across the weight's range and both depth signs.
template <Exponents E, WeightKind W, Validity V_>
double worst_lane_error(const PairModel& model) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::ConstantsIn<V> cv = c.as<V>();
  Random random(11);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    V r2, e;
    for (int l = 0; l < 4; ++l) {
      const double r = 0.7 + 1.1 * random.uniform();
      r2.v[l] = r * r;
      e.v[l] = -0.5 + 2.0 * random.uniform();
    }
    const pair::PairTermsIn<V> t = pair::thermoelastic_terms<E, W, V_>(r2, e, cv.geometry, cv);
    for (int l = 0; l < 4; ++l) {
      const pair::PairTerms s = pair::thermoelastic_terms<E, W, V_>(r2.v[l], e.v[l], c.geometry, c);
      worst = std::max({worst, scaled_error(t.force_over_r.v[l], s.force_over_r), scaled_error(t.energy.v[l], s.energy)});
    }
  }
  return worst;
}

TEST(Simd, PairTermsInFourLanesMatchTheScalarFormulas) {
  // The hand-vectorised kernel's arithmetic against the reference's, pair by
  // pair: the same operations in the same order, so equal to rounding (FMA
  // contraction may differ).
  EXPECT_LT((worst_lane_error<Exponents::m2n4, WeightKind::cubic, Validity::gas>(PairModel{})), 1e-13);
  EXPECT_LT((worst_lane_error<Exponents::m2n4, WeightKind::cubic, Validity::clamp>(PairModel{})), 1e-13);
  PairModel general;
  general.material.m = 6;
  general.material.n = 12;
  general.material.weight = WeightKind::none;
  general.material.r_c = 1.8;
  EXPECT_LT((worst_lane_error<Exponents::general, WeightKind::none, Validity::error>(general)), 1e-13);
}

}  // namespace
}  // namespace molten
