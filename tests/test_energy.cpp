// Mechanical energy in NVE runs: with uniform psi and no heat flow E_K + E_P
// is conserved, with the error of a second-order (velocity Verlet) or
// first-order (symplectic Euler) integrator.

#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.hpp"
#include "systems.hpp"

namespace molten {
namespace {

// Largest |E(t) - E(0)| over t in [0, duration], sampled every 10 steps.
double energy_error(double dt, Scheme scheme, const PairModel& model, double duration = 4.0) {
  testing::System s = testing::fcc_system(5, true, 0.0, 0.05, 31, 0.15);
  s.store.psi.fill(1.5);  // uniform: softer than e_o, and no gradient to drive heat
  IntegratorSettings integrator;
  integrator.dt = dt;
  integrator.scheme = scheme;
  integrator.heat = false;
  Simulation sim(s.store, s.box, model, integrator, {0.2, 10});
  const double e0 = sim.energies().mechanical();
  double worst = 0.0;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; k += 10) {
    sim.run(10);
    worst = std::max(worst, std::abs(sim.energies().mechanical() - e0));
  }
  EXPECT_FALSE(sim.features().heat);
  return worst;
}

PairModel nearest_neighbour_model() {
  PairModel model;
  model.material.r_b = 1.3;  // the lattice stays a crystal (docs/model.md, "3-D close packing")
  return model;
}

TEST(Energy, VelocityVerletConservesAndConvergesSecondOrder) {
  const PairModel model = nearest_neighbour_model();
  const double coarse = energy_error(0.01, Scheme::velocity_verlet, model);
  const double fine = energy_error(0.005, Scheme::velocity_verlet, model);
  EXPECT_LT(coarse / 500.0, 1e-3) << "per-particle energy error at dt = 0.01";
  EXPECT_GT(coarse, 0.0);
  const double ratio = coarse / fine;
  EXPECT_GT(ratio, 3.4);
  EXPECT_LT(ratio, 4.6);
}

TEST(Energy, SymplecticEulerConvergesFirstOrder) {
  const PairModel model = nearest_neighbour_model();
  // At dt = 0.01 its error is no longer in the asymptotic regime (2.6 against 2.1 at 0.005).
  const double ratio = energy_error(0.005, Scheme::symplectic_euler, model) /
                       energy_error(0.0025, Scheme::symplectic_euler, model);
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 2.4);
}

TEST(Energy, SeedCutoffConservesThroughCollapse) {
  // With r_b = sqrt(3) r_o the FCC crystal collapses into dense clusters, turning
  // potential into kinetic energy; the total is still conserved.
  const double coarse = energy_error(0.005, Scheme::velocity_verlet, PairModel{}, 2.0);
  const double fine = energy_error(0.0025, Scheme::velocity_verlet, PairModel{}, 2.0);
  EXPECT_LT(coarse / 500.0, 1e-3);
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.0);
}

}  // namespace
}  // namespace molten
