#pragma once
// The simulation box: open or periodic per axis, orthorhombic.

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace molten {

using Vec3 = Eigen::Vector3d;

// An orthorhombic box [lo, hi). Along a periodic axis particles are wrapped into
// [lo, hi) and pair vectors follow the minimum-image convention; along an open
// axis lo and hi only describe where the scene starts, and particles may leave.
class Box {
 public:
  Box() = default;
  // Open along every axis.
  static Box open(const Vec3& lo, const Vec3& hi);
  static Box periodic(const Vec3& lo, const Vec3& hi);
  Box(const Vec3& lo, const Vec3& hi, std::array<bool, 3> periodic);

  [[nodiscard]] const Vec3& lo() const { return lo_; }
  [[nodiscard]] const Vec3& hi() const { return hi_; }
  [[nodiscard]] Vec3 lengths() const { return hi_ - lo_; }
  [[nodiscard]] bool periodic(int axis) const { return periodic_[axis]; }
  [[nodiscard]] bool any_periodic() const { return periodic_[0] || periodic_[1] || periodic_[2]; }

  // Kernels apply the minimum image branch-free as d -= L * nearbyint(d * inv_L);
  // along an open axis L = inv_L = 0 and the correction vanishes.
  [[nodiscard]] double image_length(int axis) const { return periodic_[axis] ? hi_[axis] - lo_[axis] : 0.0; }
  [[nodiscard]] double inverse_image_length(int axis) const {
    return periodic_[axis] ? 1.0 / (hi_[axis] - lo_[axis]) : 0.0;
  }

  [[nodiscard]] double minimum_image(double d, int axis) const {
    return d - image_length(axis) * std::nearbyint(d * inverse_image_length(axis));
  }
  [[nodiscard]] Vec3 minimum_image(const Vec3& d) const {
    return {minimum_image(d[0], 0), minimum_image(d[1], 1), minimum_image(d[2], 2)};
  }
  // The coordinate wrapped into [lo, hi) along a periodic axis; unchanged along an open one.
  [[nodiscard]] double wrap(double x, int axis) const;

  // Throws std::invalid_argument when a periodic length is shorter than twice
  // `range`: the minimum image would then miss pairs.
  void require_minimum_image(double range) const;

 private:
  Vec3 lo_ = Vec3::Zero();
  Vec3 hi_ = Vec3::Ones();
  std::array<bool, 3> periodic_{false, false, false};
};

}  // namespace molten
