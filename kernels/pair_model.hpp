#pragma once
// The material and pair-model parameters of the thermal-particle model
// (docs/model.md maps each to the seed's equations).

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace molten {

// w(r): `cubic` is 1 below r_a, 2t^3 - 3t^2 + 1 on [r_a, r_b], 0 beyond r_b;
// `none` is the plain m-n potential with a sharp cutoff r_c.
enum class WeightKind { cubic, none };

// How the pair heat flow of eq. 6.7 is scaled:
//   seed       (1/n_i) k (theta_j - theta_i) / (r^2 / 4)        the seed's form
//   dimension  (1/n_i) k (theta_j - theta_i) / (r^2 / (2 d))    k lap(theta) in d dimensions
//   symmetric  2/(n_i + n_j) k (theta_j - theta_i) / (r^2 / 4)  conserves sum psi exactly
enum class HeatScaling { seed, dimension, symmetric };

// What happens where e_ij <= 0, i.e. psi at or above h e_o, where the seed's
// potential inverts (footnote to 6.7): `error` stops the run naming the
// particle; `clamp` holds e_ij at 0 (the pair stops interacting); `gas` keeps
// the bound part at e_ij = 0 and adds a purely repulsive term of depth |e_ij|,
// the m-n shape shifted up by one and cut at its minimum r_o, as the seed suggests.
enum class Validity { error, clamp, gas };

// Which neighbours the heat sum of eq. 6.7 runs over, and how strongly:
// `full` is the seed's form, every j in N_i = {r < r_b} at full strength;
// `smooth` weights each term by w(r) and takes n_i = sum_j w(r_ij), so a
// neighbour enters and leaves the sum continuously as it crosses r_b.
enum class HeatWeight { full, smooth };

// A symmetric 3x3 conductivity tensor K: k_ij = d^T K d / r^2 along the pair.
struct ConductivityTensor {
  double xx = 1.0, yy = 1.0, zz = 1.0, xy = 0.0, xz = 0.0, yz = 0.0;
  [[nodiscard]] double along(double dx, double dy, double dz) const {
    return xx * dx * dx + yy * dy * dy + zz * dz * dz + 2.0 * (xy * dx * dy + xz * dx * dz + yz * dy * dz);
  }
  // Upper bound of d^T K d / r^2 (Gershgorin), for the stability estimate.
  [[nodiscard]] double bound() const;
};

struct Material {
  double e_o = 1.0;   // dissociation energy at zero thermal energy
  double r_o = 1.0;   // equilibrium separation
  int m = 2;          // attractive exponent, m < n
  int n = 4;          // repulsive exponent
  double h = 12.0;    // average neighbour count in e_ij = e_o - (psi_i + psi_j)/(2h), eq. 6.13
  double r_a = 1.0;                   // weight stays 1 below r_a (default r_o)
  double r_b = 1.7320508075688772;    // weight reaches 0 at r_b (default sqrt(3) r_o)
  WeightKind weight = WeightKind::cubic;
  double r_c = 1.7320508075688772;    // sharp cutoff for WeightKind::none
  double specific_heat = 1.0;         // sigma, eq. 6.5
  double conductivity = 1.0;          // k, eq. 6.7
  Validity validity = Validity::error;
  double expansion = 0.0;             // alpha of eq. 6.15: r_o(psi) = r_o (1 + alpha psi)
  std::optional<ConductivityTensor> conductivity_tensor;  // anisotropic K (replaces k)
};

// The coefficients of one pair of materials after the mixing rules
// (docs/model.md, "Several materials"): e_o geometric mean, r_o, r_a, r_b, h
// and alpha arithmetic means. k is mixed per particle pair (harmonic mean).
struct MixedPair {
  double e_o, r_o, r_a, r_b, h, expansion;
};
MixedPair mix(const Material& a, const Material& b);

struct PairModel {
  Material material;  // material 0, and the only one of most scenes
  // Materials 1, 2, ... (the store's material column indexes them). Their
  // exponents, weight kind and validity policy must equal material 0's.
  std::vector<Material> other_materials;
  HeatScaling heat_scaling = HeatScaling::seed;
  HeatWeight heat_weight = HeatWeight::full;
  int dimension = 3;  // d of the `dimension` scaling: 2 for a sheet, 3 for a volume
  double pair_damping = 0.0;  // gamma of the bond dashpot (0: off)

  [[nodiscard]] std::size_t material_count() const { return 1 + other_materials.size(); }
  [[nodiscard]] const Material& material_at(std::size_t k) const {
    return k == 0 ? material : other_materials.at(k - 1);
  }
  // Pairs need per-pair coefficients: several materials, or thermal expansion.
  [[nodiscard]] bool mixed_pairs() const;
  // Some pair conducts heat: a material with k > 0, or a non-zero tensor.
  [[nodiscard]] bool conducts() const;
  // The largest expansion factor 1 + |alpha| h e_o any pair can reach (1 without expansion).
  [[nodiscard]] double max_expansion() const;

  // The interaction range: r_b for the cubic weight, r_c for `none`; with
  // several materials or expansion, the largest r_b any pair can reach.
  [[nodiscard]] double cutoff() const;
  // Throws std::invalid_argument naming the offending parameter.
  void validate() const;
};

// Membership of N_i is decided on r^2 < cutoff^2 (1 - kMembershipTolerance):
// perfect lattices put whole shells exactly at r_b (the second shell of a
// hexagonal sheet, the third of FCC), where round-off in the positions would
// otherwise let a random subset in. The band excluded is 1e-9 r_b wide and the
// cubic weight there is below 1e-17, so the force is unaffected.
inline constexpr double kMembershipTolerance = 2e-9;

const char* to_string(WeightKind w);
const char* to_string(HeatWeight w);
const char* to_string(HeatScaling s);
const char* to_string(Validity v);

}  // namespace molten
