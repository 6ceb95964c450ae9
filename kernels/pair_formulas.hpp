#pragma once
// The pair physics, written once: every kernel (reference and parallel) calls
// these functions and nothing else for its arithmetic. To add a potential,
// add its shape here beside mn_shape() and a feature value in features.hpp.
//
// Conventions: d = x_j - x_i (the seed's r_ij), r = |d|. A pair's contribution
// to particle i's force is force_over_r * d, with force_over_r = (dU/dr) / r.

#include <cmath>
#include <cstdint>
#include <vector>

#include "features.hpp"
#include "pair_model.hpp"
#include "simd/vec.hpp"

namespace molten::pair {

// The formulas below are templates in their arithmetic type R: double, float
// or simd::Vec<N> (N pairs at once). They call sqrt and select unqualified,
// so each type finds its own, and simd::min / simd::max, which have both.
using simd::select;
using simd::sqrt;
using std::sqrt;

// The lengths of one pair's potential and weight: the model's (Constants::geometry),
// or a mixed material pair's scaled by thermal expansion (at_scale). R is the
// pair arithmetic's type: double or simd::Vec<4> or <8> in double, simd::Vec8f or Vec16f in the
// mixed-precision rows (float, its scalar twin, in the tests).
template <typename R>
struct GeometryIn {
  R r_o = 1, r_o2 = 1;
  R r_a = 1, inv_width = 1;  // cubic weight: 1 / (r_b - r_a)
  R cutoff2 = 3;             // membership: r^2 < cutoff2 (kMembershipTolerance applied)

  // Eq. 6.15 applied to every length of the pair: r_o, r_a, r_b times s.
  [[nodiscard]] GeometryIn at_scale(R s) const {
    const R s2 = s * s;
    return {r_o * s, r_o2 * s2, r_a * s, inv_width / s, cutoff2 * s2};
  }
  template <typename T>
  [[nodiscard]] GeometryIn<T> as() const {
    return {T(r_o), T(r_o2), T(r_a), T(inv_width), T(cutoff2)};
  }
};
using Geometry = GeometryIn<double>;

// Per-step constants derived from a PairModel, so the pair loop does no division
// by parameters and no parameter lookups. Always computed in double (from());
// the mixed-precision rows, whose blocks hold N doubles, use a copy in 2 N
// floats (as<simd::Vec<2 * N, float>>()).
template <typename R>
struct ConstantsIn {
  R e_o = 1;
  R two_h_e_o = 24;           // 2 h e_o: psi_i + psi_j at which e_ij vanishes
  R inv_2h = R(1) / 24;
  GeometryIn<R> geometry;
  int m = 2, n = 4;
  R inv_n_minus_m = R(0.5);   // 1 / (n - m)
  R mn_over_n_minus_m = 4;    // m n / (n - m)
  R geometric_factor = 4;     // 4 (seed, symmetric) or 2d (dimension): the factor where k is per pair
  R heat_factor = 4;          // k times the geometric factor (Conduction::uniform); over C for Capacity::uniform
  R pair_damping = 0;         // gamma of the bond dashpot
  ConductivityTensor tensor;  // K of Conduction::tensor (double: only the double kernels use it)

  static ConstantsIn<double> from(const PairModel& model);
  template <typename T>
  [[nodiscard]] ConstantsIn<T> as() const {
    return {T(e_o),          T(two_h_e_o),          T(inv_2h),       geometry.template as<T>(),
            m,               n,                     T(inv_n_minus_m), T(mn_over_n_minus_m),
            T(geometric_factor), T(heat_factor),    T(pair_damping), tensor};
  }
};
using Constants = ConstantsIn<double>;

// The coefficients of one pair of materials (PairModel::material_at), after
// the mixing rules: what Pairing::mixed gathers per pair.
struct MixedCoefficients {
  double two_h_e_o, inv_2h;
  Geometry geometry;    // at psi = 0
  double expansion;     // alpha of eq. 6.15
  double h_e_o;         // mean psi beyond which the expansion stops growing (the validity limit)
};

// The table of all material pairs, row-major by (material_i, material_j).
struct MixingTable {
  std::size_t materials = 0;
  std::vector<MixedCoefficients> pairs;

  static MixingTable from(const PairModel& model);
  [[nodiscard]] const MixedCoefficients& at(std::int32_t a, std::int32_t b) const {
    return pairs[static_cast<std::size_t>(a) * materials + static_cast<std::size_t>(b)];
  }
};

inline Geometry geometry_of(double r_o, double r_a, double r_b, double cutoff) {
  return {r_o, r_o * r_o, r_a, 1.0 / (r_b - r_a), cutoff * cutoff * (1.0 - kMembershipTolerance)};
}

template <typename R>
ConstantsIn<double> ConstantsIn<R>::from(const PairModel& model) {
  const Material& p = model.material;
  Constants c;
  c.e_o = p.e_o;
  c.two_h_e_o = 2.0 * p.h * p.e_o;
  c.inv_2h = 1.0 / (2.0 * p.h);
  const double rc = p.weight == WeightKind::cubic ? p.r_b : p.r_c;
  c.geometry = geometry_of(p.r_o, p.r_a, p.r_b, rc);
  if (p.weight != WeightKind::cubic) c.geometry.inv_width = 0.0;
  c.m = p.m;
  c.n = p.n;
  c.inv_n_minus_m = 1.0 / (p.n - p.m);
  c.mn_over_n_minus_m = static_cast<double>(p.m * p.n) / (p.n - p.m);
  const double geometric = model.heat_scaling == HeatScaling::dimension ? 2.0 * model.dimension : 4.0;
  c.geometric_factor = geometric;
  c.heat_factor = p.conductivity * geometric;
  c.pair_damping = model.pair_damping;
  if (p.conductivity_tensor) c.tensor = *p.conductivity_tensor;
  return c;
}

inline MixingTable MixingTable::from(const PairModel& model) {
  MixingTable t;
  t.materials = model.material_count();
  for (std::size_t a = 0; a < t.materials; ++a) {
    for (std::size_t b = 0; b < t.materials; ++b) {
      const MixedPair p = mix(model.material_at(a), model.material_at(b));
      t.pairs.push_back({2.0 * p.h * p.e_o, 1.0 / (2.0 * p.h), geometry_of(p.r_o, p.r_a, p.r_b, p.r_b),
                         p.expansion, p.h * p.e_o});
    }
  }
  return t;
}

// Thermal expansion, eq. 6.15 with psi_1 = 0: the pair's lengths scale by
// 1 + alpha psibar, psibar = (psi_i + psi_j)/2 held within +-h e_o (past the
// validity limit the bound pair is gone, and the list's range stays finite).
inline double expansion_scale(double psi_i, double psi_j, double alpha, double h_e_o) {
  double mean = 0.5 * (psi_i + psi_j);
  mean = mean > h_e_o ? h_e_o : (mean < -h_e_o ? -h_e_o : mean);
  return 1.0 + alpha * mean;
}

// What a mixed pair uses of its table entry at the particles' psi.
struct PairCoefficients {
  double two_h_e_o, inv_2h;
  Geometry geometry;
};
inline PairCoefficients coefficients_at(const MixedCoefficients& m, double psi_i, double psi_j) {
  return {m.two_h_e_o, m.inv_2h, m.geometry.at_scale(expansion_scale(psi_i, psi_j, m.expansion, m.h_e_o))};
}

// The coefficients of pair (i, j) of materials a, b: a mixed pair's from the
// table at the pair's psi, any other pair's the model's. For the paths that
// branch at run time (reference, stability); the parallel kernel picks at compile time.
inline PairCoefficients coefficients_for(bool mixed, const Constants& c, const MixingTable& table, std::int32_t a,
                                         std::int32_t b, double psi_i, double psi_j) {
  if (!mixed) return {c.two_h_e_o, c.inv_2h, c.geometry};
  return coefficients_at(table.at(a, b), psi_i, psi_j);
}

// k_ij of two particles of conductivities k_i, k_j: the harmonic mean, which is
// the series conductance of two half-bonds (zero if either is zero).
inline double harmonic_mean(double k_i, double k_j) {
  const double sum = k_i + k_j;
  return sum > 0.0 ? 2.0 * k_i * k_j / sum : 0.0;
}

// Thermoelastic depth, eq. 6.13: e_ij = e_o - (psi_i + psi_j) / (2h), written as
// (2h e_o - psi_i - psi_j) / (2h) so that it is exactly zero at the validity
// limit psi_i + psi_j = 2h e_o, with or without FMA contraction.
template <typename D>
inline D depth(D psi_i, D psi_j, D two_h_e_o, D inv_2h) {
  return (two_h_e_o - (psi_i + psi_j)) * inv_2h;
}
inline double depth(double psi_i, double psi_j, const Constants& c) {
  return depth(psi_i, psi_j, c.two_h_e_o, c.inv_2h);
}

template <typename R>
struct WeightValueIn {
  R w;      // w(r)
  R dw_dr;  // w'(r)
};
using WeightValue = WeightValueIn<double>;

// Cubic weight, branch-free so it vectorises: t = clamp((r - r_a)/(r_b - r_a), 0, 1),
// w = 2t^3 - 3t^2 + 1, w' = 6t(t - 1)/(r_b - r_a). w and w' are continuous at both ends.
template <typename R>
inline WeightValueIn<R> cubic_weight(R r, const GeometryIn<R>& g) {
  // max(0, min(1, x)): the same value as 0 if x < 0, 1 if x > 1, else x, for every x.
  const R t = simd::max(R(0), simd::min(R(1), (r - g.r_a) * g.inv_width));
  return {R(1) + t * t * (R(2) * t - R(3)), (R(6) * g.inv_width) * t * (t - R(1))};
}

template <typename R>
inline R int_power(R s, int k) {
  R p = 1;
  for (int i = 0; i < k; ++i) p *= s;
  return p;
}

template <typename R>
struct ShapeIn {
  R phi;          // phi / e_ij = (m s^n - n s^m) / (n - m), s = r_o / r  (eq. 6.13)
  R dphi_over_r;  // (d phi / dr) / (e_ij r) = m n / (n - m) (s^m - s^n) / r^2
};
using Shape = ShapeIn<double>;

// The m-n shape per unit depth. The m = 2, n = 4 path needs only r^2:
// phi = s^4 - 2 s^2, (dphi/dr)/r = 4 (s^2 - s^4) / r^2.
template <Exponents E, typename R>
inline ShapeIn<R> mn_shape(R r2, R inv_r, const GeometryIn<R>& g, const ConstantsIn<R>& c) {
  if constexpr (E == Exponents::m2n4) {
    const R inv_r2 = R(1) / r2;
    const R s2 = g.r_o2 * inv_r2;
    const R s4 = s2 * s2;
    return {s4 - R(2) * s2, R(4) * (s2 - s4) * inv_r2};
  } else {
    const R s = g.r_o * inv_r;
    const R sm = int_power(s, c.m);
    const R sn = int_power(s, c.n);
    return {(R(c.m) * sn - R(c.n) * sm) * c.inv_n_minus_m, c.mn_over_n_minus_m * (sm - sn) * inv_r * inv_r};
  }
}

template <typename R>
struct PairTermsIn {
  R energy;        // U_ij = w(r) e_ij phi(r)
  R force_over_r;  // (dU/dr) / r = e_ij (w' phi + w phi') / r
};
using PairTerms = PairTermsIn<double>;

// The weighted thermoelastic m-n pair: energy and the exact radial derivative
// with the depth e held fixed (the force is the gradient at frozen psi).
template <Exponents E, WeightKind W, typename R>
inline PairTermsIn<R> pair_terms(R r2, R e, const GeometryIn<R>& g, const ConstantsIn<R>& c) {
  if constexpr (W == WeightKind::cubic) {
    const R r = sqrt(r2);
    const R inv_r = R(1) / r;
    const WeightValueIn<R> wv = cubic_weight(r, g);
    const ShapeIn<R> s = mn_shape<E>(r2, inv_r, g, c);
    return {e * wv.w * s.phi, e * (wv.dw_dr * inv_r * s.phi + wv.w * s.dphi_over_r)};
  } else {
    const R inv_r = E == Exponents::m2n4 ? R(0) : R(1) / sqrt(r2);
    const ShapeIn<R> s = mn_shape<E>(r2, inv_r, g, c);
    return {e * s.phi, e * s.dphi_over_r};
  }
}

// The gas branch's purely repulsive pair of depth e_gas >= 0: the m-n shape
// shifted up by one and cut at its minimum, w(r) e_gas (phi + 1) for r < r_o and
// 0 beyond. It is continuous with its slope at r_o, never attracts (phi' < 0
// and w' <= 0 there) and vanishes as e_gas -> 0, so the switch at e_ij = 0 is
// continuous.
template <Exponents E, WeightKind W, typename R>
inline PairTermsIn<R> repulsive_terms(R r2, R e_gas, const GeometryIn<R>& g, const ConstantsIn<R>& c) {
  const R r = sqrt(r2);
  const R inv_r = R(1) / r;
  const ShapeIn<R> s = mn_shape<E>(r2, inv_r, g, c);
  WeightValueIn<R> wv{1, 0};
  if constexpr (W == WeightKind::cubic) wv = cubic_weight(r, g);
  const R inside = select(r2 < g.r_o2, e_gas, R(0));
  const R lifted = s.phi + R(1);
  return {inside * wv.w * lifted, inside * (wv.dw_dr * inv_r * lifted + wv.w * s.dphi_over_r)};
}

// The thermoelastic pair under a validity policy (pair_model.hpp, Validity).
// With `error` the caller guarantees e_ij > 0 (Simulation checks psi < h e_o).
template <Exponents E, WeightKind W, Validity V, typename R>
inline PairTermsIn<R> thermoelastic_terms(R r2, R e, const GeometryIn<R>& g, const ConstantsIn<R>& c) {
  if constexpr (V == Validity::error) {
    return pair_terms<E, W>(r2, e, g, c);
  } else if constexpr (V == Validity::clamp) {
    return pair_terms<E, W>(r2, select(e > R(0), e, R(0)), g, c);
  } else {
    const PairTermsIn<R> bound = pair_terms<E, W>(r2, select(e > R(0), e, R(0)), g, c);
    const PairTermsIn<R> gas = repulsive_terms<E, W>(r2, select(e < R(0), -e, R(0)), g, c);
    return {bound.energy + gas.energy, bound.force_over_r + gas.force_over_r};
  }
}

// Pair damping: a dashpot along the bond, scaled by the weight, so the force on
// i is damping_over_r2 * d with damping_over_r2 = gamma w(r) ((v_j - v_i) . d) / r^2.
// It opposes relative motion along the bond only, and conserves momentum.
template <WeightKind W, typename R>
inline R damping_over_r2(R r2, R dv_dot_d, const GeometryIn<R>& g, const ConstantsIn<R>& c) {
  R w = 1;
  if constexpr (W == WeightKind::cubic) w = cubic_weight(sqrt(r2), g).w;
  return c.pair_damping * w * dv_dot_d / r2;
}

// One neighbour's term of the heat sum, eq. 6.7 without its constant factors:
// (theta_j - theta_i) / r^2 (psi in place of theta with one capacity C for
// all, Capacity::uniform). The caller scales the sum by heat_factor / n_i
// (seed, dimension) or each term by 2 / (n_i + n_j) (symmetric). The difference
// is always taken in double: in float it would cancel where theta is large and
// the gradient small.
template <typename R, typename D>
inline R heat_term(D theta_i, D theta_j, R r2) { return R(theta_j - theta_i) / r2; }

// Scale of the symmetric variant: 2 / (n_i + n_j), so flow i<-j equals minus j<-i.
template <typename D>
inline D symmetric_scale(D n_i, D n_j) { return 2.0 / (n_i + n_j); }

// Temperature, eq. 6.5: theta = psi / (sigma m).
inline double temperature(double psi, double specific_heat, double mass) { return psi / (specific_heat * mass); }

}  // namespace molten::pair
