// simd::Vec against the scalar arithmetic it stands in for: the transpose, the
// tail mask, and the pair formulas at R = Vec against R = double.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/random.hpp"
#include "kernels/pair_formulas.hpp"
#include "kernels/simd/vec.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using V = simd::Vec<4>;
using testing::scaled_error;

// Four lanes (the rows without AVX-512) and eight (the rows with it).
template <int N>
void expect_load_transposed_reads_each_record_into_its_lane() {
  std::vector<double> records(4 * 20);
  for (std::size_t k = 0; k < records.size(); ++k) records[k] = static_cast<double>(k);
  const std::uint32_t j[8] = {7, 0, 3, 11, 19, 1, 12, 5};
  simd::Vec<N> a, b, c, d;
  simd::load_transposed(records.data(), j, a, b, c, d);
  for (int l = 0; l < N; ++l) {
    EXPECT_EQ(a.v[l], 4.0 * j[l]) << N << " lanes, lane " << l;
    EXPECT_EQ(b.v[l], 4.0 * j[l] + 1) << N << " lanes, lane " << l;
    EXPECT_EQ(c.v[l], 4.0 * j[l] + 2) << N << " lanes, lane " << l;
    EXPECT_EQ(d.v[l], 4.0 * j[l] + 3) << N << " lanes, lane " << l;
  }
}

TEST(Simd, LoadTransposedReadsEachRecordIntoItsLane) {
  expect_load_transposed_reads_each_record_into_its_lane<4>();
  expect_load_transposed_reads_each_record_into_its_lane<8>();
}

template <int N>
void expect_first_lanes_mask_the_tail() {
  using W = simd::Vec<N>;
  for (std::uint32_t live = 0; live <= N; ++live) {
    const W picked = simd::select(simd::first_lanes<N>(live), W(1.0), W(0.0));
    EXPECT_EQ(simd::horizontal_sum(picked), static_cast<double>(live)) << N << " lanes";
    for (int l = 0; l < N; ++l) EXPECT_EQ(picked.v[l], l < static_cast<int>(live) ? 1.0 : 0.0) << N << " lanes";
  }
}

TEST(Simd, FirstLanesAndSelectMaskTheTail) {
  expect_first_lanes_mask_the_tail<4>();
  expect_first_lanes_mask_the_tail<8>();
}

// min and max lane by lane as their scalar twins: a < b ? a : b, b where the
// comparison is false (a NaN on either side, equal values, zeros of either sign).
template <typename W, typename S, int N>
void expect_min_max_as_the_scalar_twins() {
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S as[] = {1, -2, 0, -0.0f, nan, 3, 5, 7};
  const S bs[] = {2, -3, -0.0f, 0, 4, nan, 5, -7};
  W a, b;
  for (int l = 0; l < N; ++l) a.v[l] = as[l % 8], b.v[l] = bs[l % 8];
  const W lo = simd::min(a, b), hi = simd::max(a, b);
  using Bits = std::conditional_t<sizeof(S) == 8, std::uint64_t, std::uint32_t>;
  for (int l = 0; l < N; ++l) {
    const S want_lo = simd::min(a.v[l], b.v[l]), want_hi = simd::max(a.v[l], b.v[l]);
    EXPECT_EQ(std::bit_cast<Bits>(lo.v[l]), std::bit_cast<Bits>(want_lo)) << N << " lanes, lane " << l;
    EXPECT_EQ(std::bit_cast<Bits>(hi.v[l]), std::bit_cast<Bits>(want_hi)) << N << " lanes, lane " << l;
  }
}

TEST(Simd, MinAndMaxAreTheScalarTwinsLaneByLane) {
  expect_min_max_as_the_scalar_twins<simd::Vec<4>, double, 4>();
  expect_min_max_as_the_scalar_twins<simd::Vec<8>, double, 8>();
  expect_min_max_as_the_scalar_twins<simd::Vec8f, float, 8>();
  expect_min_max_as_the_scalar_twins<simd::Vec16f, float, 16>();
}

// The largest scaled difference between the pair terms at R = Vec (L lanes of
// S) and at R = S, over random pairs across the weight's range and both depth signs.
template <typename Vec, typename S, int L, Exponents E, WeightKind W, Validity V_>
double worst_lane_error(const PairModel& model) {
  const pair::Constants c = pair::Constants::from(model);
  const pair::ConstantsIn<Vec> cv = c.as<Vec>();
  const pair::ConstantsIn<S> cs = c.as<S>();
  Random random(11);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Vec r2, e;
    for (int l = 0; l < L; ++l) {
      const double r = 0.7 + 1.1 * random.uniform();
      r2.v[l] = static_cast<S>(r * r);
      e.v[l] = static_cast<S>(-0.5 + 2.0 * random.uniform());
    }
    const pair::PairTermsIn<Vec> t = pair::thermoelastic_terms<E, W, V_>(r2, e, cv.geometry, cv);
    for (int l = 0; l < L; ++l) {
      const pair::PairTermsIn<S> s = pair::thermoelastic_terms<E, W, V_>(r2.v[l], e.v[l], cs.geometry, cs);
      worst = std::max({worst, scaled_error(t.force_over_r.v[l], s.force_over_r), scaled_error(t.energy.v[l], s.energy)});
    }
  }
  return worst;
}

// m = 6, n = 12 without the weight: the general exponents' path.
PairModel general_model() {
  PairModel general;
  general.material.m = 6;
  general.material.n = 12;
  general.material.weight = WeightKind::none;
  general.material.r_c = 1.8;
  return general;
}

TEST(Simd, PairTermsInFourLanesMatchTheScalarFormulas) {
  // The hand-vectorised kernel's arithmetic without AVX-512 against the reference's, pair by
  // pair: the same operations in the same order, so equal to rounding (FMA
  // contraction may differ).
  EXPECT_LT((worst_lane_error<V, double, 4, Exponents::m2n4, WeightKind::cubic, Validity::gas>(PairModel{})), 1e-13);
  EXPECT_LT((worst_lane_error<V, double, 4, Exponents::m2n4, WeightKind::cubic, Validity::clamp>(PairModel{})), 1e-13);
  EXPECT_LT((worst_lane_error<V, double, 4, Exponents::general, WeightKind::none, Validity::error>(general_model())),
            1e-13);
}

TEST(Simd, PairTermsInEightDoubleLanesMatchTheScalarFormulas) {
  // The double rows' arithmetic under AVX-512, as for four lanes.
  using V8 = simd::Vec<8>;
  EXPECT_LT((worst_lane_error<V8, double, 8, Exponents::m2n4, WeightKind::cubic, Validity::gas>(PairModel{})), 1e-13);
  EXPECT_LT((worst_lane_error<V8, double, 8, Exponents::m2n4, WeightKind::cubic, Validity::clamp>(PairModel{})), 1e-13);
  EXPECT_LT((worst_lane_error<V8, double, 8, Exponents::general, WeightKind::none, Validity::error>(general_model())),
            1e-13);
}

// Two blocks of N doubles into one of 2 N floats and back (N = 4: 256-bit
// registers; N = 8: 512-bit, the mixed rows under AVX-512).
template <int N>
void expect_narrow_rounds_each_lane_once_and_widen_is_exact() {
  const double values[] = {1.0 / 3.0, -2.5e-9, 1e30, 0.1, 7.0, -1.0 / 7.0, 3.0e-40, 12345.678,
                           -0.0,      2e-45,   -1e38, 0.7, 1.0 / 9.0, 65504.1, -3.3e-20, 1e-7};
  simd::Vec<N> lo, hi;
  for (int l = 0; l < N; ++l) lo.v[l] = values[l], hi.v[l] = values[N + l];
  const simd::Vec<2 * N, float> f = simd::narrow(lo, hi);
  for (int l = 0; l < N; ++l) {
    EXPECT_EQ(f.v[l], static_cast<float>(lo.v[l])) << N << " lanes, lane " << l;
    EXPECT_EQ(f.v[l + N], static_cast<float>(hi.v[l])) << N << " lanes, lane " << l + N;
  }
  simd::Vec<N> back_lo, back_hi;
  simd::widen(f, back_lo, back_hi);
  for (int l = 0; l < N; ++l) {
    EXPECT_EQ(back_lo.v[l], static_cast<double>(f.v[l])) << N << " lanes, lane " << l;
    EXPECT_EQ(back_hi.v[l], static_cast<double>(f.v[l + N])) << N << " lanes, lane " << l + N;
  }
}

TEST(Simd, NarrowRoundsEachLaneOnceAndWidenIsExact) {
  expect_narrow_rounds_each_lane_once_and_widen_is_exact<4>();
  expect_narrow_rounds_each_lane_once_and_widen_is_exact<8>();
}

TEST(Simd, PairTermsInEightFloatLanesMatchTheScalarFloatFormulas) {
  // The mixed-precision rows' arithmetic without AVX-512 against the scalar float formulas:
  // equal to float rounding (6e-8 relative), up to FMA contraction, for
  // forces up to about 25 here (measured 2.1e-7 scaled for the first).
  using F8 = simd::Vec8f;
  EXPECT_LT((worst_lane_error<F8, float, 8, Exponents::m2n4, WeightKind::cubic, Validity::gas>(PairModel{})), 2e-6);
  EXPECT_LT((worst_lane_error<F8, float, 8, Exponents::m2n4, WeightKind::cubic, Validity::clamp>(PairModel{})), 2e-6);
  EXPECT_LT((worst_lane_error<F8, float, 8, Exponents::m2n4, WeightKind::cubic, Validity::error>(PairModel{})), 2e-6);
  EXPECT_LT((worst_lane_error<F8, float, 8, Exponents::general, WeightKind::none, Validity::error>(general_model())),
            2e-6);
}

TEST(Simd, PairTermsInSixteenFloatLanesMatchTheScalarFloatFormulas) {
  // The same for the mixed rows under AVX-512.
  using F16 = simd::Vec16f;
  EXPECT_LT((worst_lane_error<F16, float, 16, Exponents::m2n4, WeightKind::cubic, Validity::gas>(PairModel{})), 2e-6);
  EXPECT_LT((worst_lane_error<F16, float, 16, Exponents::m2n4, WeightKind::cubic, Validity::clamp>(PairModel{})),
            2e-6);
  EXPECT_LT((worst_lane_error<F16, float, 16, Exponents::m2n4, WeightKind::cubic, Validity::error>(PairModel{})),
            2e-6);
  EXPECT_LT((worst_lane_error<F16, float, 16, Exponents::general, WeightKind::none, Validity::error>(general_model())),
            2e-6);
}

}  // namespace
}  // namespace molten
