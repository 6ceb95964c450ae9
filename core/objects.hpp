#pragma once
// Collision objects: half-space planes, spheres and axis-aligned boxes, static
// or moving along a path, with restitution and Coulomb friction. Any object
// may also be a heat source or sink (core/heat_sources.hpp).

#include <optional>
#include <string>
#include <vector>

#include "box.hpp"
#include "particle_store.hpp"
#include "schedule.hpp"

namespace molten {

enum class ObjectShape { plane, sphere, box };
const char* to_string(ObjectShape s);

// Heat exchange with particles touching the object: d psi_i / dt gains
// conductance (T_object(t) - theta_i) for every particle whose centre lies
// within particle_radius + contact_distance of the surface.
struct ObjectHeat {
  Schedule temperature{0.0};
  double conductance = 1.0;
  double contact_distance = 0.25;
};

struct CollisionObject {
  std::string name;
  ObjectShape shape = ObjectShape::plane;
  MotionPath path;                           // plane: a point on it; sphere and box: the centre
  Vec3 normal = Vec3::UnitZ();           // plane: unit normal pointing to the particles' side
  double radius = 1.0;                   // sphere
  Vec3 half_extent = Vec3::Ones();       // box
  double restitution = 0.5;              // normal velocity kept after a contact, 0..1
  double friction = 0.3;                 // Coulomb coefficient
  bool collides = true;                  // false: a heat source only, particles pass through
  std::optional<ObjectHeat> heat;

  struct Surface {
    double distance;  // signed distance of a point from the surface, positive outside
    Vec3 normal;      // outward unit normal at the nearest surface point
  };
  [[nodiscard]] Surface surface(const Vec3& x, double t) const;
  // The same with the path's position at t already evaluated (path.position(t)),
  // for the loops over particles: the path (sines, powers) once per object.
  [[nodiscard]] Surface surface_about(const Vec3& x, const Vec3& centre) const;
};

// Keeps particles, spheres of radius particle_radius, outside every colliding
// object at time t: a penetrating particle is put back on the surface; if it
// moves inwards relative to the object, its normal relative velocity v_n
// becomes -restitution v_n and its tangential relative velocity shrinks by at
// most friction (1 + restitution) |v_n| (Coulomb), never reversing.
void resolve_contacts(ParticleStore& store, const std::vector<CollisionObject>& objects, double t,
                      double particle_radius);

}  // namespace molten
