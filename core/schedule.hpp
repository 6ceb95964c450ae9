#pragma once
// Piecewise-linear functions of time: object temperatures that follow a
// schedule, and kinematic object paths.

#include <stdexcept>
#include <vector>

#include "box.hpp"

namespace molten {

// Value at time t, linear between the points, constant before the first and after the last.
class Schedule {
 public:
  Schedule() = default;
  explicit Schedule(double constant) : times_{0.0}, values_{constant} {}
  // times strictly increasing, same length as values, at least one point.
  Schedule(std::vector<double> times, std::vector<double> values);

  [[nodiscard]] double at(double t) const;
  [[nodiscard]] bool empty() const { return times_.empty(); }
  [[nodiscard]] const std::vector<double>& times() const { return times_; }
  [[nodiscard]] const std::vector<double>& values() const { return values_; }

 private:
  std::vector<double> times_;
  std::vector<double> values_;
};

// A position that moves linearly between waypoints (at rest outside them).
class MotionPath {
 public:
  MotionPath() = default;
  explicit MotionPath(const Vec3& fixed) : times_{0.0}, points_{fixed} {}
  MotionPath(std::vector<double> times, std::vector<Vec3> points);
  // Starts at `start` at t = 0 and moves with constant velocity.
  static MotionPath constant_velocity(const Vec3& start, const Vec3& velocity);

  [[nodiscard]] Vec3 position(double t) const;
  [[nodiscard]] Vec3 velocity(double t) const;
  // Multiplies every position (and the constant velocity) by f, keeping the timing.
  void scale(double f);
  [[nodiscard]] bool moves() const { return points_.size() > 1 || velocity_.squaredNorm() > 0.0; }

 private:
  std::vector<double> times_;
  std::vector<Vec3> points_;
  Vec3 velocity_ = Vec3::Zero();  // constant_velocity only
};

}  // namespace molten
