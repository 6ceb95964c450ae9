// The pair formulas against analytic values and finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "core/random.hpp"
#include "kernels/pair_formulas.hpp"
#include "kernels/reference/pair_kernel.hpp"
#include "tolerance.hpp"

namespace molten {
namespace {

using testing::scaled_error;

PairModel model_with(int m, int n, WeightKind weight = WeightKind::cubic) {
  PairModel model;
  model.material.m = m;
  model.material.n = n;
  model.material.weight = weight;
  return model;
}

template <Exponents E, WeightKind W>
double energy_at(double r, double e, const pair::Constants& c) {
  return pair::pair_terms<E, W>(r * r, e, c.geometry, c).energy;
}

TEST(PairFormulas, MinimumIsMinusDepthAtEquilibrium) {
  for (auto [m, n] : {std::pair{2, 4}, {3, 6}, {6, 12}, {1, 2}}) {
    const pair::Constants c = pair::Constants::from(model_with(m, n));
    for (double e : {1.0, 0.3, 7.5}) {
      const pair::PairTerms t = pair::pair_terms<Exponents::general, WeightKind::none>(1.0, e, c.geometry, c);
      EXPECT_NEAR(t.energy, -e, 1e-14 * e) << "m = " << m << ", n = " << n;
      EXPECT_NEAR(t.force_over_r, 0.0, 1e-14 * e);
      // A minimum: higher on both sides.
      EXPECT_GT((energy_at<Exponents::general, WeightKind::none>(0.99, e, c)), -e);
      EXPECT_GT((energy_at<Exponents::general, WeightKind::none>(1.01, e, c)), -e);
    }
  }
}

TEST(PairFormulas, DepthFollowsThermalEnergy) {
  const pair::Constants c = pair::Constants::from(PairModel{});
  // e_ij = e_o - (psi_i + psi_j) / (2h), h = 12 (eq. 6.13).
  EXPECT_DOUBLE_EQ(pair::depth(0.0, 0.0, c), 1.0);
  EXPECT_DOUBLE_EQ(pair::depth(6.0, 6.0, c), 0.5);
  EXPECT_DOUBLE_EQ(pair::depth(12.0, 12.0, c), 0.0);  // psi = h e_o: the validity limit
  EXPECT_DOUBLE_EQ(pair::depth(-12.0, 0.0, c), 1.5);  // negative psi stiffens
}

TEST(PairFormulas, WeightAndSlopeContinuousAtBothEnds) {
  const pair::Constants c = pair::Constants::from(PairModel{});
  const double ra = 1.0, rb = std::sqrt(3.0), eps = 1e-9;
  for (double r : {ra, rb}) {
    const pair::WeightValue below = pair::cubic_weight(r - eps, c.geometry), above = pair::cubic_weight(r + eps, c.geometry);
    EXPECT_NEAR(below.w, above.w, 1e-8);
    EXPECT_NEAR(below.dw_dr, above.dw_dr, 1e-7);
  }
  EXPECT_DOUBLE_EQ(pair::cubic_weight(ra, c.geometry).w, 1.0);
  EXPECT_DOUBLE_EQ(pair::cubic_weight(rb, c.geometry).w, 0.0);
  EXPECT_DOUBLE_EQ(pair::cubic_weight(0.5, c.geometry).dw_dr, 0.0);
  EXPECT_DOUBLE_EQ(pair::cubic_weight(2.0, c.geometry).dw_dr, 0.0);
  // Midpoint: t = 1/2 gives w = 1/2 and w' = -1.5 / (r_b - r_a).
  const pair::WeightValue mid = pair::cubic_weight(0.5 * (ra + rb), c.geometry);
  EXPECT_NEAR(mid.w, 0.5, 1e-15);
  EXPECT_NEAR(mid.dw_dr, -1.5 / (rb - ra), 1e-14);
  // The slope is the derivative of the value.
  for (double r = 1.01; r < 1.72; r += 0.05) {
    const double fd = (pair::cubic_weight(r + 1e-6, c.geometry).w - pair::cubic_weight(r - 1e-6, c.geometry).w) / 2e-6;
    EXPECT_NEAR(pair::cubic_weight(r, c.geometry).dw_dr, fd, 1e-8);
  }
}

TEST(PairFormulas, FastPathEqualsGeneralExponents) {
  const pair::Constants c = pair::Constants::from(PairModel{});
  for (double r = 0.6; r < 1.8; r += 0.0137) {
    const double inv_r = 1.0 / r;
    const pair::Shape fast = pair::mn_shape<Exponents::m2n4>(r * r, inv_r, c.geometry, c);
    const pair::Shape general = pair::mn_shape<Exponents::general>(r * r, inv_r, c.geometry, c);
    EXPECT_LT(scaled_error(fast.phi, general.phi), 1e-14) << "r = " << r;
    EXPECT_LT(scaled_error(fast.dphi_over_r, general.dphi_over_r), 1e-14) << "r = " << r;
  }
}

// dU/dr from the pair terms against a central difference of U, for random pairs.
template <Exponents E, WeightKind W>
void check_pair_gradient(const PairModel& model, std::uint64_t seed) {
  const pair::Constants c = pair::Constants::from(model);
  Random rng(seed);
  const double h = 1e-5;
  int checked = 0;
  while (checked < 500) {
    const double r = rng.uniform(0.7, model.cutoff());
    // Skip the kinks of U'' at r_a and of U at a sharp cutoff, where a central
    // difference is only first-order accurate.
    if (std::abs(r - model.material.r_a) < 1e-3 || model.cutoff() - r < 1e-3) continue;
    const double e = rng.uniform(0.1, 2.0);
    const double fd = (energy_at<E, W>(r + h, e, c) - energy_at<E, W>(r - h, e, c)) / (2 * h);
    const double analytic = pair::pair_terms<E, W>(r * r, e, c.geometry, c).force_over_r * r;
    ASSERT_LT(scaled_error(analytic, fd), 1e-7) << "r = " << r << ", e = " << e;
    ++checked;
  }
}

TEST(PairFormulas, ForceIsMinusEnergyGradientForRandomPairs) {
  check_pair_gradient<Exponents::m2n4, WeightKind::cubic>(PairModel{}, 1);
  check_pair_gradient<Exponents::general, WeightKind::cubic>(model_with(3, 7), 2);
  check_pair_gradient<Exponents::general, WeightKind::none>(model_with(6, 12, WeightKind::none), 3);
  check_pair_gradient<Exponents::m2n4, WeightKind::none>(model_with(2, 4, WeightKind::none), 4);
}

// Forces of a 50-particle cluster with random psi against the central
// difference of its total energy, coordinate by coordinate.
void check_cluster_gradient(const PairModel& model, std::uint64_t seed) {
  ParticleStore store;
  Random rng(seed);
  while (store.size() < 50) {
    const Vec3 p(rng.uniform(0, 3.5), rng.uniform(0, 3.5), rng.uniform(0, 3.5));
    bool clear = true;
    for (std::size_t j = 0; j < store.size(); ++j) clear = clear && (store.position(j) - p).norm() > 0.75;
    if (clear) store.add({p, Vec3::Zero(), rng.uniform(0.5, 2.0), rng.uniform(-2.0, 6.0), 0});
  }
  const Box box = Box::open(Vec3::Zero(), Vec3::Constant(3.5));
  ParticleStore probe = store;
  reference::pair_kernel(model, box, probe);
  double rms = 0.0;
  for (std::size_t i = 0; i < probe.size(); ++i) rms += probe.force(i).squaredNorm();
  rms = std::sqrt(rms / static_cast<double>(probe.size()));
  ASSERT_GT(rms, 0.1) << "the cluster should be far from equilibrium";

  const double h = 1e-5;
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      ParticleStore plus = store, minus = store;
      AlignedBuffer<double>* column[3] = {&plus.x, &plus.y, &plus.z};
      AlignedBuffer<double>* column_m[3] = {&minus.x, &minus.y, &minus.z};
      (*column[a])[i] += h;
      (*column_m[a])[i] -= h;
      const double fd = -(reference::pair_kernel(model, box, plus).potential_energy -
                          reference::pair_kernel(model, box, minus).potential_energy) /
                        (2 * h);
      const double analytic = probe.force(i)[a];
      EXPECT_LT(scaled_error(analytic, fd, rms), 1e-7) << "particle " << i << " axis " << a;
    }
  }
}

TEST(PairFormulas, ForceIsMinusEnergyGradientForClusters) {
  check_cluster_gradient(PairModel{}, 11);
  check_cluster_gradient(model_with(3, 7), 12);
}

TEST(PairFormulas, HeatTermIsAntisymmetricAndScaled) {
  EXPECT_DOUBLE_EQ(pair::heat_term(1.0, 3.0, 4.0), 0.5);
  EXPECT_DOUBLE_EQ(pair::heat_term(3.0, 1.0, 4.0), -0.5);
  EXPECT_DOUBLE_EQ(pair::symmetric_scale(6.0, 12.0), 2.0 / 18.0);
  PairModel model;
  model.material.conductivity = 2.0;
  EXPECT_DOUBLE_EQ(pair::Constants::from(model).heat_factor, 8.0);  // k / (r^2 / 4)
  model.heat_scaling = HeatScaling::dimension;
  EXPECT_DOUBLE_EQ(pair::Constants::from(model).heat_factor, 12.0);  // k / (r^2 / (2 d)), d = 3
  model.dimension = 2;
  EXPECT_DOUBLE_EQ(pair::Constants::from(model).heat_factor, 8.0);
}

TEST(PairModel, ValidationNamesTheParameter) {
  PairModel model;
  model.material.m = 4;
  model.material.n = 4;
  EXPECT_THROW(
      {
        try {
          model.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("m < n"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  model = PairModel{};
  model.material.r_b = 0.9;
  EXPECT_THROW(model.validate(), std::invalid_argument);
  model = PairModel{};
  EXPECT_NO_THROW(model.validate());
}

}  // namespace
}  // namespace molten
