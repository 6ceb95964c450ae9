#pragma once
// The per-particle update loops of the integrators. Each is elementwise, so
// its result does not depend on the thread count; the pair kernels are the
// only place where particles meet.

#include <cstddef>
#include <optional>
#include <string>

#include "particle_store.hpp"

namespace molten {

enum class Scheme {
  velocity_verlet,   // kick dt/2, drift dt, forces, kick dt/2 (second order, default)
  symplectic_euler,  // kick dt, drift dt, forces (first order, one pass fewer)
};

const char* to_string(Scheme s);

// Accelerations besides F / m: uniform gravity and viscous drag dv/dt = -drag v.
struct BodyForces {
  Vec3 gravity = Vec3::Zero();
  double drag = 0.0;
};

// The kick v += dt (F / m + g - drag v), and in the same pass first_non_finite's
// probe of every column it checks, read after the kick: false where all are
// finite, true where one may not be (first_non_finite then says which, or
// finds none where only the probe's sum of finite values overflowed). For a
// kick that is a step's last pass: velocity Verlet's closing one.
bool kick_and_probe(ParticleStore& s, double dt, const BodyForces& body);
// The kick with dt_kick, then x += dt_drift v, in one pass. Returns the
// largest |v|^2 of the drift, for the blow-up check of Simulation::step.
double kick_drift(ParticleStore& s, double dt_kick, double dt_drift, const BodyForces& body);
// psi += dt d psi / dt: forward Euler on eq. 6.6.
void heat_euler(ParticleStore& s, double dt);
// heat_euler, and in the same pass the `error` validity policy's check of the
// new psi: the first particle i with psi_i >= limit[material_i], or s.size()
// where there is none. For a step's last heat update, which would otherwise
// leave psi to be read again by a pass of its own.
std::size_t heat_euler_and_check(ParticleStore& s, double dt, const double* limit);

struct NonFinite {
  std::size_t index;
  ParticleId id;
  std::string quantity;  // "position x", ..., "force z", "psi" or "heat rate"
  double value;
};

// The lowest-index particle with a non-finite position, velocity, force, psi or heat rate.
std::optional<NonFinite> first_non_finite(const ParticleStore& s);

}  // namespace molten
