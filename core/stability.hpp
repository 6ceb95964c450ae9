#pragma once
// Time-step limits from the current configuration, by Gershgorin's theorem on
// the linearised equations (docs/model.md, "Stability").
//
// Mechanics: velocity Verlet is stable for dt < 2 / omega_max, and omega_max^2
// is bounded by max_i sum_j kappa_ij (1/m_i + 1/sqrt(m_i m_j)), kappa_ij =
// |e_ij| (|(w phi)''| + |(w phi)'| / r) the norm bound of the weighted pair's
// Hessian at the pair's r (phi the m-n shape per unit depth, w the weight).
// Heat: forward Euler on d psi_i/dt = sum_j a_ij (theta_j - theta_i),
// theta = psi / (sigma m), is stable for dt < 2 / lambda_max with
// lambda_max <= max_i sum_j a_ij (c_i + c_j), c = 1 / (sigma m). For equal
// particles with the seed's scaling this is the familiar sigma m r_min^2 / (4 k).
// The heat matrix is similar to a symmetric one (a_ij is symmetric up to the
// 1 / n_i of the seed and dimension scalings), so lambda_max is at least its
// largest diagonal c_i sum_j a_ij: a step above 2 / that grows whatever the
// field (dt_heat_diverges; 2 dt_heat for equal particles).

#include "box.hpp"
#include "neighbour_list.hpp"
#include "particle_store.hpp"
#include "kernels/pair_model.hpp"

namespace molten {

struct StabilityEstimate {
  double dt_mechanics = 0.0;  // +inf with no pairs
  double dt_heat = 0.0;       // +inf with no pairs or k = 0
  double dt_heat_diverges = 0.0;  // every explicit heat step above this grows (pair terms only)
  double r_min = 0.0;         // closest pair inside the cutoff (+inf with none)

  // Substeps that keep each heat substep below safety * dt_heat.
  [[nodiscard]] int heat_substeps_for(double dt, double safety = 0.9) const;
};

// Needs an up-to-date list and n_neighbours from the last kernel call. Covers
// the pair terms only; Simulation::stability() adds the heat sources' conductances.
StabilityEstimate estimate_stability(const ParticleStore& store, const Box& box, const PairModel& model,
                                     const NeighbourList& list);

}  // namespace molten
