#pragma once
// The pair physics, written once: every kernel (reference and parallel) calls
// these functions and nothing else for its arithmetic. To add a potential,
// add its shape here beside mn_shape() and a feature value in features.hpp.
//
// Conventions: d = x_j - x_i (the seed's r_ij), r = |d|. A pair's contribution
// to particle i's force is force_over_r * d, with force_over_r = (dU/dr) / r.

#include <cmath>

#include "features.hpp"
#include "pair_model.hpp"

namespace molten::pair {

// Per-step constants derived from a PairModel, so the pair loop does no division
// by parameters and no parameter lookups.
struct Constants {
  double e_o = 1.0;
  double two_h_e_o = 24.0;        // 2 h e_o: psi_i + psi_j at which e_ij vanishes
  double inv_2h = 1.0 / 24.0;
  double r_o = 1.0, r_o2 = 1.0;
  int m = 2, n = 4;
  double inv_n_minus_m = 0.5;     // 1 / (n - m)
  double mn_over_n_minus_m = 4.0; // m n / (n - m)
  double r_a = 1.0, inv_width = 1.0;  // cubic weight: 1 / (r_b - r_a)
  double cutoff2 = 3.0;           // membership: r^2 < cutoff2 (kMembershipTolerance applied)
  double heat_factor = 4.0;       // k times the geometric factor: 4 (seed, symmetric) or 2d (dimension)
  double pair_damping = 0.0;      // gamma of the bond dashpot

  static Constants from(const PairModel& model);
};

inline Constants Constants::from(const PairModel& model) {
  const Material& p = model.material;
  Constants c;
  c.e_o = p.e_o;
  c.two_h_e_o = 2.0 * p.h * p.e_o;
  c.inv_2h = 1.0 / (2.0 * p.h);
  c.r_o = p.r_o;
  c.r_o2 = p.r_o * p.r_o;
  c.m = p.m;
  c.n = p.n;
  c.inv_n_minus_m = 1.0 / (p.n - p.m);
  c.mn_over_n_minus_m = static_cast<double>(p.m * p.n) / (p.n - p.m);
  c.r_a = p.r_a;
  c.inv_width = p.weight == WeightKind::cubic ? 1.0 / (p.r_b - p.r_a) : 0.0;
  const double rc = model.cutoff();
  c.cutoff2 = rc * rc * (1.0 - kMembershipTolerance);
  const double geometric = model.heat_scaling == HeatScaling::dimension ? 2.0 * model.dimension : 4.0;
  c.heat_factor = p.conductivity * geometric;
  c.pair_damping = model.pair_damping;
  return c;
}

// Thermoelastic depth, eq. 6.13: e_ij = e_o - (psi_i + psi_j) / (2h), written as
// (2h e_o - psi_i - psi_j) / (2h) so that it is exactly zero at the validity
// limit psi_i + psi_j = 2h e_o, with or without FMA contraction.
inline double depth(double psi_i, double psi_j, const Constants& c) {
  return (c.two_h_e_o - (psi_i + psi_j)) * c.inv_2h;
}

struct WeightValue {
  double w;      // w(r)
  double dw_dr;  // w'(r)
};

// Cubic weight, branch-free so it vectorises: t = clamp((r - r_a)/(r_b - r_a), 0, 1),
// w = 2t^3 - 3t^2 + 1, w' = 6t(t - 1)/(r_b - r_a). w and w' are continuous at both ends.
inline WeightValue cubic_weight(double r, const Constants& c) {
  double t = (r - c.r_a) * c.inv_width;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return {1.0 + t * t * (2.0 * t - 3.0), 6.0 * t * (t - 1.0) * c.inv_width};
}

inline double int_power(double s, int k) {
  double p = 1.0;
  for (int i = 0; i < k; ++i) p *= s;
  return p;
}

struct Shape {
  double phi;          // phi / e_ij = (m s^n - n s^m) / (n - m), s = r_o / r  (eq. 6.13)
  double dphi_over_r;  // (d phi / dr) / (e_ij r) = m n / (n - m) (s^m - s^n) / r^2
};

// The m-n shape per unit depth. The m = 2, n = 4 path needs only r^2:
// phi = s^4 - 2 s^2, (dphi/dr)/r = 4 (s^2 - s^4) / r^2.
template <Exponents E>
inline Shape mn_shape(double r2, double inv_r, const Constants& c) {
  if constexpr (E == Exponents::m2n4) {
    const double inv_r2 = 1.0 / r2;
    const double s2 = c.r_o2 * inv_r2;
    const double s4 = s2 * s2;
    return {s4 - 2.0 * s2, 4.0 * (s2 - s4) * inv_r2};
  } else {
    const double s = c.r_o * inv_r;
    const double sm = int_power(s, c.m);
    const double sn = int_power(s, c.n);
    return {(c.m * sn - c.n * sm) * c.inv_n_minus_m, c.mn_over_n_minus_m * (sm - sn) * inv_r * inv_r};
  }
}

struct PairTerms {
  double energy;        // U_ij = w(r) e_ij phi(r)
  double force_over_r;  // (dU/dr) / r = e_ij (w' phi + w phi') / r
};

// The weighted thermoelastic m-n pair: energy and the exact radial derivative
// with the depth e held fixed (the force is the gradient at frozen psi).
template <Exponents E, WeightKind W>
inline PairTerms pair_terms(double r2, double e, const Constants& c) {
  if constexpr (W == WeightKind::cubic) {
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const WeightValue wv = cubic_weight(r, c);
    const Shape s = mn_shape<E>(r2, inv_r, c);
    return {e * wv.w * s.phi, e * (wv.dw_dr * inv_r * s.phi + wv.w * s.dphi_over_r)};
  } else {
    const double inv_r = E == Exponents::m2n4 ? 0.0 : 1.0 / std::sqrt(r2);
    const Shape s = mn_shape<E>(r2, inv_r, c);
    return {e * s.phi, e * s.dphi_over_r};
  }
}

// The gas branch's purely repulsive pair of depth e_gas >= 0: the m-n shape
// shifted up by one and cut at its minimum, w(r) e_gas (phi + 1) for r < r_o and
// 0 beyond. It is continuous with its slope at r_o, never attracts (phi' < 0
// and w' <= 0 there) and vanishes as e_gas -> 0, so the switch at e_ij = 0 is
// continuous.
template <Exponents E, WeightKind W>
inline PairTerms repulsive_terms(double r2, double e_gas, const Constants& c) {
  const double r = std::sqrt(r2);
  const double inv_r = 1.0 / r;
  const Shape s = mn_shape<E>(r2, inv_r, c);
  WeightValue wv{1.0, 0.0};
  if constexpr (W == WeightKind::cubic) wv = cubic_weight(r, c);
  const double inside = r2 < c.r_o2 ? e_gas : 0.0;
  const double lifted = s.phi + 1.0;
  return {inside * wv.w * lifted, inside * (wv.dw_dr * inv_r * lifted + wv.w * s.dphi_over_r)};
}

// The thermoelastic pair under a validity policy (pair_model.hpp, Validity).
// With `error` the caller guarantees e_ij > 0 (Simulation checks psi < h e_o).
template <Exponents E, WeightKind W, Validity V>
inline PairTerms thermoelastic_terms(double r2, double e, const Constants& c) {
  if constexpr (V == Validity::error) {
    return pair_terms<E, W>(r2, e, c);
  } else if constexpr (V == Validity::clamp) {
    return pair_terms<E, W>(r2, e > 0.0 ? e : 0.0, c);
  } else {
    const PairTerms bound = pair_terms<E, W>(r2, e > 0.0 ? e : 0.0, c);
    const PairTerms gas = repulsive_terms<E, W>(r2, e < 0.0 ? -e : 0.0, c);
    return {bound.energy + gas.energy, bound.force_over_r + gas.force_over_r};
  }
}

// Pair damping: a dashpot along the bond, scaled by the weight, so the force on
// i is damping_over_r2 * d with damping_over_r2 = gamma w(r) ((v_j - v_i) . d) / r^2.
// It opposes relative motion along the bond only, and conserves momentum.
template <WeightKind W>
inline double damping_over_r2(double r2, double dv_dot_d, const Constants& c) {
  double w = 1.0;
  if constexpr (W == WeightKind::cubic) w = cubic_weight(std::sqrt(r2), c).w;
  return c.pair_damping * w * dv_dot_d / r2;
}

// One neighbour's term of the heat sum, eq. 6.7 without its constant factors:
// (theta_j - theta_i) / r^2. The caller scales the sum by heat_factor / n_i
// (seed, dimension) or each term by 2 / (n_i + n_j) (symmetric).
inline double heat_term(double theta_i, double theta_j, double r2) { return (theta_j - theta_i) / r2; }

// Scale of the symmetric variant: 2 / (n_i + n_j), so flow i<-j equals minus j<-i.
inline double symmetric_scale(double n_i, double n_j) { return 2.0 / (n_i + n_j); }

// Temperature, eq. 6.5: theta = psi / (sigma m).
inline double temperature(double psi, double specific_heat, double mass) { return psi / (specific_heat * mass); }

}  // namespace molten::pair
