#include "pair_model.hpp"

#include <algorithm>
#include <stdexcept>

namespace molten {
namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("pair model: " + what);
}
}  // namespace

double ConductivityTensor::bound() const {
  const double rx = std::abs(xx) + std::abs(xy) + std::abs(xz);
  const double ry = std::abs(xy) + std::abs(yy) + std::abs(yz);
  const double rz = std::abs(xz) + std::abs(yz) + std::abs(zz);
  return std::max({rx, ry, rz});
}

MixedPair mix(const Material& a, const Material& b) {
  return {std::sqrt(a.e_o * b.e_o), 0.5 * (a.r_o + b.r_o), 0.5 * (a.r_a + b.r_a),
          0.5 * (a.r_b + b.r_b),    0.5 * (a.h + b.h),     0.5 * (a.expansion + b.expansion)};
}

bool PairModel::mixed_pairs() const {
  if (!other_materials.empty()) return true;
  return material.expansion != 0.0;
}

bool PairModel::conducts() const {
  if (material.conductivity_tensor) return material.conductivity_tensor->bound() > 0.0;
  for (std::size_t k = 0; k < material_count(); ++k) {
    if (material_at(k).conductivity > 0.0) return true;
  }
  return false;
}

double PairModel::max_expansion() const {
  double s = 1.0;
  for (std::size_t a = 0; a < material_count(); ++a) {
    for (std::size_t b = a; b < material_count(); ++b) {
      const MixedPair p = mix(material_at(a), material_at(b));
      s = std::max(s, 1.0 + std::abs(p.expansion) * p.h * p.e_o);
    }
  }
  return s;
}

double PairModel::cutoff() const {
  if (material.weight == WeightKind::none) return material.r_c;
  double r_b = 0.0;
  for (std::size_t a = 0; a < material_count(); ++a) {
    for (std::size_t b = a; b < material_count(); ++b) r_b = std::max(r_b, mix(material_at(a), material_at(b)).r_b);
  }
  return r_b * max_expansion();
}

namespace {
void validate_material(const Material& p, const std::string& name) {
  require(std::isfinite(p.e_o) && p.e_o > 0.0, name + "e_o must be positive and finite");
  require(std::isfinite(p.r_o) && p.r_o > 0.0, name + "r_o must be positive and finite");
  require(p.m >= 1 && p.m < p.n && p.n <= 32, name + "exponents need 1 <= m < n <= 32 (got m = " +
                                                  std::to_string(p.m) + ", n = " + std::to_string(p.n) + ")");
  require(p.h > 0.0, name + "h must be positive");
  require(p.specific_heat > 0.0, name + "specific_heat must be positive");
  require(p.conductivity >= 0.0, name + "conductivity must be >= 0");
  if (p.weight == WeightKind::cubic) {
    require(p.r_a > 0.0, name + "r_a must be positive");
    require(p.r_b > p.r_a, name + "r_b must exceed r_a (got r_a = " + std::to_string(p.r_a) +
                               ", r_b = " + std::to_string(p.r_b) + ")");
  } else {
    require(p.r_c > 0.0, name + "r_c must be positive");
  }
  // (6.15) is linear in psi; beyond a factor 1/2 either way the lattice
  // spacing would change by more than the neighbour shells are apart.
  require(std::isfinite(p.expansion) && std::abs(p.expansion) * p.h * p.e_o <= 0.5,
          name + "expansion needs |alpha| h e_o <= 0.5 (got " + std::to_string(std::abs(p.expansion) * p.h * p.e_o) +
              ")");
  if (p.conductivity_tensor) {
    const ConductivityTensor& k = *p.conductivity_tensor;
    // Positive semi-definite, by its leading minors, so no pair conducts heat uphill.
    const double m2 = k.xx * k.yy - k.xy * k.xy;
    const double m3 = k.xx * (k.yy * k.zz - k.yz * k.yz) - k.xy * (k.xy * k.zz - k.yz * k.xz) +
                      k.xz * (k.xy * k.yz - k.yy * k.xz);
    require(k.xx >= 0.0 && k.yy >= 0.0 && k.zz >= 0.0 && m2 >= 0.0 && m3 >= -1e-12 * k.bound(),
            name + "the conductivity tensor must be positive semi-definite");
  }
}
}  // namespace

void PairModel::validate() const {
  const Material& p = material;
  validate_material(p, "");
  for (std::size_t k = 0; k < other_materials.size(); ++k) {
    const Material& o = other_materials[k];
    const std::string name = "material " + std::to_string(k + 1) + ": ";
    validate_material(o, name);
    require(o.m == p.m && o.n == p.n, name + "all materials need the same exponents m, n");
    require(o.weight == p.weight && o.validity == p.validity, name + "all materials need the same weight and validity");
    require(!o.conductivity_tensor && !p.conductivity_tensor, "a conductivity tensor needs a scene of one material");
  }
  require(!mixed_pairs() || p.weight == WeightKind::cubic,
          "several materials and thermal expansion need the cubic weight (r_b scales with r_o)");
  require(heat_weight == HeatWeight::full || p.weight == WeightKind::cubic,
          "heat_weight = smooth needs the cubic weight");
  require(heat_weight == HeatWeight::full || heat_scaling != HeatScaling::symmetric,
          "heat_weight = smooth is available with the seed and dimension scalings");
  require(!mixed_pairs() || heat_scaling != HeatScaling::symmetric,
          "several materials and thermal expansion are available with the seed and dimension scalings");
  require(dimension == 2 || dimension == 3, "dimension must be 2 or 3");
  require(std::isfinite(pair_damping) && pair_damping >= 0.0, "pair damping must be >= 0");
}

const char* to_string(HeatWeight w) { return w == HeatWeight::full ? "full" : "smooth"; }

const char* to_string(WeightKind w) { return w == WeightKind::cubic ? "cubic" : "none"; }

const char* to_string(Validity v) {
  switch (v) {
    case Validity::error: return "error";
    case Validity::clamp: return "clamp";
    case Validity::gas: return "gas";
  }
  return "?";
}

const char* to_string(HeatScaling s) {
  switch (s) {
    case HeatScaling::seed: return "seed";
    case HeatScaling::dimension: return "dimension";
    case HeatScaling::symmetric: return "symmetric";
  }
  return "?";
}

}  // namespace molten
