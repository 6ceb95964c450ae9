#include "box.hpp"

#include <stdexcept>
#include <string>

namespace molten {

Box::Box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic) : lo_(lo), hi_(hi), periodic_(periodic) {
  for (int a = 0; a < 3; ++a) {
    if (!(hi_[a] > lo_[a]) || !std::isfinite(lo_[a]) || !std::isfinite(hi_[a])) {
      throw std::invalid_argument("box: axis " + std::to_string(a) + " needs finite lo < hi (lo = " +
                                  std::to_string(lo_[a]) + ", hi = " + std::to_string(hi_[a]) + ")");
    }
  }
}

Box Box::open(const Vec3& lo, const Vec3& hi) { return Box(lo, hi, {false, false, false}); }
Box Box::periodic(const Vec3& lo, const Vec3& hi) { return Box(lo, hi, {true, true, true}); }

double Box::wrap(double x, int axis) const {
  if (!periodic_[axis]) return x;
  const double length = hi_[axis] - lo_[axis];
  double shifted = x - lo_[axis];
  shifted -= length * std::floor(shifted / length);
  // floor() can leave exactly `length` for tiny negative inputs.
  if (shifted >= length) shifted -= length;
  return lo_[axis] + shifted;
}

void Box::require_minimum_image(double range) const {
  for (int a = 0; a < 3; ++a) {
    if (periodic_[a] && hi_[a] - lo_[a] < 2.0 * range) {
      throw std::invalid_argument("box: periodic axis " + std::to_string(a) + " has length " +
                                  std::to_string(hi_[a] - lo_[a]) + ", shorter than twice the neighbour range " +
                                  std::to_string(range) + "; enlarge the box or make the axis open");
    }
  }
}

}  // namespace molten
