#pragma once
// A pinhole camera and the default view of a scene: a 3/4 view from above,
// with z taken as up, far enough back that a whole bounding box fits.

#include "box.hpp"
#include "particle_store.hpp"

namespace molten::render {

struct Camera {
  Vec3 position{10.0, -10.0, 10.0};
  Vec3 look_at = Vec3::Zero();
  Vec3 up = Vec3::UnitZ();
  double fov_degrees = 35.0;  // vertical field of view
};

// The camera's orthonormal frame. A point p has camera coordinates
// x = (p - origin).right, y = (p - origin).up, z = (p - origin).forward: x to
// the right of the picture, y up it, z the depth in front of the camera.
struct ViewBasis {
  Vec3 origin, right, up, forward;

  [[nodiscard]] Vec3 to_camera(const Vec3& p) const {
    const Vec3 q = p - origin;
    return {q.dot(right), q.dot(up), q.dot(forward)};
  }
};

// Throws std::invalid_argument when the camera cannot define a view: a
// non-finite vector, look_at at the position, up along the view direction, or
// a field of view outside (0, 180) degrees.
ViewBasis view_basis(const Camera& camera);

// An axis-aligned bounding box.
struct Bounds {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
};

// Bounds of the particles with finite positions; a zero box at the origin when there are none.
Bounds particle_bounds(const ParticleStore& store);

struct ViewFit {
  double aspect = 16.0 / 9.0;  // width / height of the picture
  double pad = 0.5;            // grown onto the box on every side: the particle radius
  double fov_degrees = 35.0;
  // Parts of the picture's width and height the box may cover; the width leaves
  // room for the colour bar at the right edge.
  double fill_width = 0.82;
  double fill_height = 0.9;
  double azimuth_degrees = 35.0;    // turned from the -y axis towards +x
  double elevation_degrees = 30.0;  // above the x-y plane
};

// The camera looking at the box's centre from the fit's direction, at the
// smallest distance at which all eight (padded) corners fall inside the
// allowed part of the picture; the box, being convex, then fits whole.
Camera default_camera(const Bounds& bounds, const ViewFit& fit = {});
inline Camera default_camera(const Box& box, const ViewFit& fit = {}) {
  return default_camera(Bounds{box.lo(), box.hi()}, fit);
}

}  // namespace molten::render
