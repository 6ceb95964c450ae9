#pragma once
// Test systems shared by several test files.

#include <cmath>
#include <numbers>

#include "core/lattice.hpp"
#include "core/particle_store.hpp"
#include "core/random.hpp"

namespace molten::testing {

struct System {
  ParticleStore store;
  Box box;
};

// A jittered FCC block with a smooth non-uniform psi in [0, 2 psi_amp] and small
// random velocities; periodic, or open in a box with room around it.
inline System fcc_system(int cells, bool periodic, double psi_amp = 1.0, double jitter = 0.05,
                         std::uint64_t seed = 7, double speed = 0.05) {
  LatticeSpec spec;
  spec.kind = LatticeKind::fcc;
  spec.cells = {cells, cells, cells};
  spec.jitter = jitter;
  spec.seed = seed;
  System s;
  add_lattice(s.store, spec);
  s.box = lattice_box(spec);
  if (!periodic) s.box = Box::open(s.box.lo(), s.box.hi());
  const Vec3 L = s.box.lengths();
  Random rng(seed + 1);
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    const double u = 2.0 * std::numbers::pi * s.store.x[i] / L[0];
    const double v = 2.0 * std::numbers::pi * s.store.y[i] / L[1];
    s.store.psi[i] = psi_amp * (1.0 + std::sin(u) * std::cos(v));
    s.store.vx[i] = rng.uniform(-speed, speed);
    s.store.vy[i] = rng.uniform(-speed, speed);
    s.store.vz[i] = rng.uniform(-speed, speed);
  }
  return s;
}

// N particles uniform in an open cube of side `side` (a gas or a crowd).
inline System random_cloud(std::size_t n, double side, std::uint64_t seed = 3) {
  System s;
  Random rng(seed);
  for (std::size_t i = 0; i < n; ++i) {
    ParticleInit p;
    p.position = {rng.uniform(0.0, side), rng.uniform(0.0, side), rng.uniform(0.0, side)};
    p.psi = rng.uniform(0.0, 2.0);
    s.store.add(p);
  }
  s.box = Box::open(Vec3::Zero(), Vec3::Constant(side));
  return s;
}

}  // namespace molten::testing
