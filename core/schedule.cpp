#include "schedule.hpp"

#include <algorithm>
#include <cmath>

namespace molten {
namespace {

void check_times(const std::vector<double>& times, std::size_t values, const char* what) {
  if (times.empty() || times.size() != values) {
    throw std::invalid_argument(std::string(what) + ": needs at least one point, with as many times as values");
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1]))) {
      throw std::invalid_argument(std::string(what) + ": times must be finite and strictly increasing");
    }
  }
}

// Index k of the segment [times[k], times[k+1]] holding t, for t inside the range.
std::size_t segment(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return static_cast<std::size_t>(it - times.begin()) - 1;
}

}  // namespace

Schedule::Schedule(std::vector<double> times, std::vector<double> values)
    : times_(std::move(times)), values_(std::move(values)) {
  check_times(times_, values_.size(), "schedule");
}

double Schedule::at(double t) const {
  if (times_.empty()) return 0.0;
  if (t <= times_.front()) return values_.front();
  if (t >= times_.back()) return values_.back();
  const std::size_t k = segment(times_, t);
  const double u = (t - times_[k]) / (times_[k + 1] - times_[k]);
  return values_[k] + u * (values_[k + 1] - values_[k]);
}

MotionPath::MotionPath(std::vector<double> times, std::vector<Vec3> points) : times_(std::move(times)), points_(std::move(points)) {
  check_times(times_, points_.size(), "path");
}

MotionPath MotionPath::constant_velocity(const Vec3& start, const Vec3& velocity) {
  MotionPath p(start);
  p.velocity_ = velocity;
  return p;
}

void MotionPath::scale(double f) {
  for (Vec3& p : points_) p *= f;
  velocity_ *= f;
}

Vec3 MotionPath::position(double t) const {
  if (points_.empty()) return Vec3::Zero();
  if (points_.size() == 1) return points_.front() + velocity_ * t;
  if (t <= times_.front()) return points_.front();
  if (t >= times_.back()) return points_.back();
  const std::size_t k = segment(times_, t);
  const double u = (t - times_[k]) / (times_[k + 1] - times_[k]);
  return points_[k] + u * (points_[k + 1] - points_[k]);
}

Vec3 MotionPath::velocity(double t) const {
  if (points_.size() <= 1) return velocity_;
  if (t < times_.front() || t >= times_.back()) return Vec3::Zero();
  const std::size_t k = segment(times_, t);
  return (points_[k + 1] - points_[k]) / (times_[k + 1] - times_[k]);
}

}  // namespace molten
