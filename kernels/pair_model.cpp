#include "pair_model.hpp"

#include <stdexcept>

namespace molten {
namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("pair model: " + what);
}
}  // namespace

void PairModel::validate() const {
  const Material& p = material;
  require(std::isfinite(p.e_o) && p.e_o > 0.0, "e_o must be positive and finite");
  require(std::isfinite(p.r_o) && p.r_o > 0.0, "r_o must be positive and finite");
  require(p.m >= 1 && p.m < p.n && p.n <= 32, "exponents need 1 <= m < n <= 32 (got m = " + std::to_string(p.m) +
                                                  ", n = " + std::to_string(p.n) + ")");
  require(p.h > 0.0, "h must be positive");
  require(p.specific_heat > 0.0, "specific_heat must be positive");
  require(p.conductivity >= 0.0, "conductivity must be >= 0");
  require(dimension == 2 || dimension == 3, "dimension must be 2 or 3");
  require(std::isfinite(pair_damping) && pair_damping >= 0.0, "pair damping must be >= 0");
  if (p.weight == WeightKind::cubic) {
    require(p.r_a > 0.0, "r_a must be positive");
    require(p.r_b > p.r_a, "r_b must exceed r_a (got r_a = " + std::to_string(p.r_a) +
                               ", r_b = " + std::to_string(p.r_b) + ")");
  } else {
    require(p.r_c > 0.0, "r_c must be positive");
  }
}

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
