#include "render/camera.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace molten::render {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

ViewBasis view_basis(const Camera& camera) {
  if (!camera.position.allFinite() || !camera.look_at.allFinite() || !camera.up.allFinite())
    throw std::invalid_argument("camera: position, look_at and up must be finite");
  if (!(camera.fov_degrees > 0.0 && camera.fov_degrees < 180.0))
    throw std::invalid_argument("camera: fov_degrees must lie in (0, 180)");
  const Vec3 view = camera.look_at - camera.position;
  if (view.norm() == 0.0) throw std::invalid_argument("camera: look_at equals position");
  const Vec3 forward = view.normalized();
  const Vec3 side = forward.cross(camera.up);
  // Relative test: a tiny up or a long view vector alone does not make the frame degenerate.
  if (side.norm() <= 1e-9 * camera.up.norm()) throw std::invalid_argument("camera: up is parallel to the view direction");
  const Vec3 right = side.normalized();
  return {camera.position, right, right.cross(forward), forward};
}

Bounds particle_bounds(const ParticleStore& store) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(inf), hi = Vec3::Constant(-inf);
  for (std::size_t i = 0; i < store.size(); ++i) {
    const Vec3 p = store.position(i);
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (lo[0] > hi[0]) return {};
  return {lo, hi};
}

Camera default_camera(const Bounds& bounds, const ViewFit& fit) {
  const double az = radians(fit.azimuth_degrees);
  const double el = radians(fit.elevation_degrees);
  // Unit vector from the centre towards the camera.
  const Vec3 back{std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)};
  const Vec3 centre = 0.5 * (bounds.lo + bounds.hi);

  Camera camera;
  camera.fov_degrees = fit.fov_degrees;
  camera.look_at = centre;
  camera.position = centre + back;
  const ViewBasis basis = view_basis(camera);

  const double tan_v = std::tan(0.5 * radians(fit.fov_degrees)) * fit.fill_height;
  const double tan_h = std::tan(0.5 * radians(fit.fov_degrees)) * fit.aspect * fit.fill_width;
  const Vec3 lo = bounds.lo - Vec3::Constant(fit.pad);
  const Vec3 hi = bounds.hi + Vec3::Constant(fit.pad);
  // With the camera at distance D behind the centre, a corner at offset q lies
  // at depth D + q.forward and fits while |q.right| <= (D + q.forward) tan_h,
  // and likewise upwards: each corner sets a lower bound on D.
  double distance = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{(corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1], (corner & 4) ? hi[2] : lo[2]};
    const Vec3 q = p - centre;
    const double depth = q.dot(basis.forward);
    // The last term keeps every corner in front of the camera, also one on the view axis.
    distance = std::max({distance, std::abs(q.dot(basis.right)) / tan_h - depth,
                         std::abs(q.dot(basis.up)) / tan_v - depth, fit.pad - depth});
  }
  camera.position = centre + distance * back;
  return camera;
}

}  // namespace molten::render
