#pragma once
// The reference pair kernel: scalar, double precision, no OpenMP, written for
// clarity. It is the oracle for kernels/parallel/pair_kernel.hpp: same pair
// formulas (kernels/pair_formulas.hpp), plain loops, runtime branches, the
// general m-n exponent path always, its own brute-force neighbour search.

#include "core/box.hpp"
#include "core/particle_store.hpp"
#include "kernels/kernel_result.hpp"
#include "kernels/pair_model.hpp"
#include "kernels/reference/brute_force_neighbours.hpp"

namespace molten::reference {

// Computes, for every particle, the force (fx, fy, fz, pair damping included), the heat rate
// d psi / dt of eq. 6.7 (heat_rate), n_i (n_neighbours) and returns E_P with
// each pair counted once. Temperatures come from psi, mass and the material's
// or the particle's specific heat; the theta column is not read.
KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& store, const NeighbourSets& sets);

// The same, with brute_force_neighbours() at the model's cutoff.
KernelResult pair_kernel(const PairModel& model, const Box& box, ParticleStore& store);

}  // namespace molten::reference
