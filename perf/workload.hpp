#pragma once
// The standard benchmark workload (docs/performance.md): a jittered FCC block
// in its periodic lattice box, default pair model, non-uniform psi, small random
// velocities, sorted along the cell grid by a first neighbour-list build.
// Each size is built once per process and cached, so no benchmark pays for setup.

#include <cstddef>
#include <cstdint>

#include "core/box.hpp"
#include "core/lattice.hpp"
#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"
#include "kernels/pair_model.hpp"
#include "kernels/reference/brute_force_neighbours.hpp"

namespace molten::perf {

// FCC unit cells per side of the standard sizes: 4 n^3 particles.
inline constexpr int kCells32k = 20;   // 32,000
inline constexpr int kCells256k = 40;  // 256,000
inline constexpr int kCells2M = 80;    // 2,048,000

struct WorkloadParameters {
  double jitter = 0.02;         // uniform displacement per coordinate, units of r_o
  double psi_mean = 1.5;        // psi = psi_mean (1 + sin(2 pi x/Lx) cos(2 pi y/Ly)): 0 .. 3
  double velocity = 0.05;       // each velocity component uniform in [-velocity, velocity), net momentum removed
  double skin = 0.2;
  std::uint64_t seed = 20240601;
};

struct Workload {
  int cells = 0;
  LatticeSpec spec;
  Box box;
  PairModel model;                // default: m = 2, n = 4, r_a = 1, r_b = sqrt(3), seed scaling, k = 1
  NeighbourSettings neighbours;   // skin 0.2, reorder_every 10
  ParticleStore store;            // sorted along the cell grid; kernels may overwrite F, heat_rate, theta, n_i
  NeighbourList list;             // built on `store`, valid for the cached positions
  std::size_t useful_pairs = 0;   // sum of n_i: listed pairs inside the cutoff

  [[nodiscard]] std::size_t size() const { return store.size(); }
  [[nodiscard]] double particles() const { return static_cast<double>(store.size()); }
  [[nodiscard]] double listed_pairs() const { return static_cast<double>(list.pair_entries()); }
  // ParticleStore::bytes() + NeighbourList::bytes(), per particle.
  [[nodiscard]] double bytes_per_particle() const;
};

// Builds a fresh workload (not cached).
Workload make_workload(int cells, const WorkloadParameters& parameters = {});

// The cached standard workload with `cells` FCC cells per side. Benchmarks may
// overwrite the kernel output columns, never positions, psi or the ordering.
Workload& standard_workload(int cells);

// The workload's Verlet list as the reference kernel's NeighbourSets (each row
// ascending), cached per size: O(listed pairs), never the O(N^2) brute force.
const reference::NeighbourSets& reference_sets(int cells);

}  // namespace molten::perf
