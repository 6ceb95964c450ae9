#include "objects.hpp"

#include <algorithm>
#include <cmath>

namespace molten {

const char* to_string(ObjectShape s) {
  switch (s) {
    case ObjectShape::plane: return "plane";
    case ObjectShape::sphere: return "sphere";
    case ObjectShape::box: return "box";
  }
  return "?";
}

CollisionObject::Surface CollisionObject::surface(const Vec3& x, double t) const {
  return surface_about(x, path.position(t));
}

CollisionObject::Surface CollisionObject::surface_about(const Vec3& x, const Vec3& c) const {
  switch (shape) {
    case ObjectShape::plane:
      return {(x - c).dot(normal), normal};
    case ObjectShape::sphere: {
      const Vec3 d = x - c;
      const double r = d.norm();
      return {r - radius, r > 0.0 ? Vec3(d / r) : Vec3(Vec3::UnitZ())};
    }
    case ObjectShape::box: {
      const Vec3 d = x - c;
      const Vec3 q = d.cwiseAbs() - half_extent;
      const Vec3 sign = d.unaryExpr([](double v) { return v < 0.0 ? -1.0 : 1.0; });
      if ((q.array() > 0.0).any()) {
        const Vec3 out = q.cwiseMax(0.0);
        return {out.norm(), Vec3(out.cwiseProduct(sign).normalized())};
      }
      // Inside: the nearest face.
      Eigen::Index axis = 0;
      const double depth = q.maxCoeff(&axis);
      Vec3 n = Vec3::Zero();
      n[axis] = sign[axis];
      return {depth, n};
    }
  }
  return {1.0, normal};
}

void resolve_contacts(ParticleStore& s, const std::vector<CollisionObject>& objects, double t,
                      double particle_radius) {
  const std::size_t n = s.size();
  for (const CollisionObject& obj : objects) {
    if (!obj.collides) continue;
    const Vec3 v_obj = obj.path.velocity(t);
    const Vec3 centre = obj.path.position(t);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 x = s.position(i);
      const CollisionObject::Surface surf = obj.surface_about(x, centre);
      const double overlap = particle_radius - surf.distance;
      if (!(overlap > 0.0)) continue;
      const Vec3 p = x + overlap * surf.normal;
      s.x[i] = p[0], s.y[i] = p[1], s.z[i] = p[2];
      const Vec3 v_rel = s.velocity(i) - v_obj;
      const double vn = v_rel.dot(surf.normal);
      if (vn >= 0.0) continue;
      const Vec3 vt = v_rel - vn * surf.normal;
      const double vt_norm = vt.norm();
      const double dvn = (1.0 + obj.restitution) * -vn;
      const double keep = vt_norm > 0.0 ? std::max(0.0, 1.0 - obj.friction * dvn / vt_norm) : 0.0;
      const Vec3 v = v_obj + keep * vt - obj.restitution * vn * surf.normal;
      s.vx[i] = v[0], s.vy[i] = v[1], s.vz[i] = v[2];
    }
  }
}

}  // namespace molten
