// Collision objects, schedules and paths.

#include <gtest/gtest.h>

#include <cmath>

#include "core/objects.hpp"
#include "core/schedule.hpp"

namespace molten {
namespace {

ParticleStore one_particle(const Vec3& x, const Vec3& v) {
  ParticleStore s;
  s.add({x, v, 1.0, 0.0, 0});
  return s;
}

CollisionObject ground(double restitution, double friction) {
  CollisionObject o;
  o.shape = ObjectShape::plane;
  o.path = MotionPath(Vec3::Zero());
  o.normal = Vec3::UnitZ();
  o.restitution = restitution;
  o.friction = friction;
  return o;
}

TEST(Contacts, RestitutionReversesAndScalesNormalVelocity) {
  ParticleStore s = one_particle({0, 0, 0.3}, {0, 0, -2.0});
  resolve_contacts(s, {ground(0.5, 0.0)}, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(s.z[0], 0.5);   // back on the surface
  EXPECT_DOUBLE_EQ(s.vz[0], 1.0);  // -e v_n
}

TEST(Contacts, CoulombFrictionLimitsTangentialChange) {
  // dv_n = (1 + e) |v_n| = 1.5; friction 0.4 removes at most 0.6 of |v_t| = 2.
  ParticleStore s = one_particle({0, 0, 0.4}, {2.0, 0, -1.0});
  resolve_contacts(s, {ground(0.5, 0.4)}, 0.0, 0.5);
  EXPECT_NEAR(s.vx[0], 1.4, 1e-15);
  // A slow slide stops and is not reversed.
  ParticleStore slow = one_particle({0, 0, 0.4}, {0.1, 0, -1.0});
  resolve_contacts(slow, {ground(0.5, 0.4)}, 0.0, 0.5);
  EXPECT_EQ(slow.vx[0], 0.0);
}

TEST(Contacts, SeparatingOrDistantParticlesAreLeftAlone) {
  ParticleStore away = one_particle({0, 0, 0.4}, {0, 0, 1.0});
  resolve_contacts(away, {ground(0.5, 0.4)}, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(away.vz[0], 1.0);
  EXPECT_DOUBLE_EQ(away.z[0], 0.5);  // still pushed out of the object
  ParticleStore far = one_particle({0, 0, 3.0}, {1.0, 0, -1.0});
  resolve_contacts(far, {ground(0.5, 0.4)}, 0.0, 0.5);
  EXPECT_EQ(far.position(0), Vec3(0, 0, 3.0));
  EXPECT_EQ(far.velocity(0), Vec3(1.0, 0, -1.0));
}

TEST(Contacts, SphereAndBoxKeepParticlesOutside) {
  CollisionObject sphere;
  sphere.shape = ObjectShape::sphere;
  sphere.path = MotionPath(Vec3(1, 2, 3));
  sphere.radius = 2.0;
  CollisionObject box;
  box.shape = ObjectShape::box;
  box.path = MotionPath(Vec3(10, 0, 0));
  box.half_extent = Vec3(1, 2, 3);
  ParticleStore s;
  s.add({Vec3(1, 2, 3) + Vec3(1, 1, 0), Vec3::Zero(), 1, 0, 0});  // inside the sphere
  s.add({Vec3(10.9, 0.5, 0.0), Vec3(-1, 0, 0), 1, 0, 0});           // inside the box near its +x face
  resolve_contacts(s, {sphere, box}, 0.0, 0.5);
  EXPECT_NEAR((s.position(0) - Vec3(1, 2, 3)).norm(), 2.5, 1e-12);
  EXPECT_NEAR(s.x[1], 11.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.vx[1], 0.5);  // default restitution 0.5
  EXPECT_NEAR(box.surface(Vec3(12, 3, 0), 0.0).distance, std::sqrt(2.0), 1e-12);  // outside a corner edge
}

TEST(Contacts, MovingObjectPushesParticles) {
  CollisionObject piston = ground(0.0, 0.0);
  piston.path = MotionPath::constant_velocity(Vec3::Zero(), Vec3(0, 0, 1.0));
  ParticleStore s = one_particle({0, 0, 2.2}, Vec3::Zero());
  resolve_contacts(s, {piston}, 2.0, 0.5);  // the plane is at z = 2 by now
  EXPECT_DOUBLE_EQ(s.z[0], 2.5);
  EXPECT_DOUBLE_EQ(s.vz[0], 1.0);  // carried with the piston (e = 0)
}

TEST(Schedule, PiecewiseLinearAndClamped) {
  const Schedule t({0.0, 10.0, 20.0}, {1.0, 5.0, 5.0});
  EXPECT_DOUBLE_EQ(t.at(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(t.at(5.0), 3.0);
  EXPECT_DOUBLE_EQ(t.at(15.0), 5.0);
  EXPECT_DOUBLE_EQ(t.at(99.0), 5.0);
  EXPECT_DOUBLE_EQ(Schedule(2.5).at(7.0), 2.5);
  EXPECT_THROW(Schedule({1.0, 1.0}, {0.0, 1.0}), std::invalid_argument);
}

TEST(MotionPath, WaypointsGivePositionAndVelocity) {
  const MotionPath p({0.0, 2.0}, {Vec3(0, 0, 0), Vec3(4, 0, 0)});
  EXPECT_EQ(p.position(1.0), Vec3(2, 0, 0));
  EXPECT_EQ(p.velocity(1.0), Vec3(2, 0, 0));
  EXPECT_EQ(p.position(3.0), Vec3(4, 0, 0));
  EXPECT_EQ(p.velocity(3.0), Vec3::Zero());
  const MotionPath c = MotionPath::constant_velocity(Vec3(1, 1, 1), Vec3(0, 0, -1));
  EXPECT_EQ(c.position(2.0), Vec3(1, 1, -1));
  EXPECT_TRUE(c.moves());
  EXPECT_FALSE(MotionPath(Vec3::Zero()).moves());
}

}  // namespace
}  // namespace molten
