#pragma once
// A measured study, not a production path: GROMACS-style cluster pairs for
// the standard workload's kernel (issue 5 asks to try them; docs/performance.md,
// "Cluster pairs, measured"). The benchmarks cluster_study/* time it beside
// kernel_parallel/force_heat in the same run.
//
// The particles are put in columns of the x-y plane about one cluster wide,
// sorted along z within each, and cut into clusters of kClusterSize. A
// cluster's list holds every cluster whose bounding box comes within the list
// radius of its own, so the kernel loads a neighbour cluster's x, y, z, psi
// and theta as five aligned vectors (no gathers, no per-pair index) and runs
// it against each of the cluster's particles: kClusterSize x kClusterSize
// pairs per listed entry, most of them outside the cutoff.
//
// It serves the standard workload's features only (force and heat, one
// material, per-particle norm, in double) and a box periodic on every axis;
// build_cluster_pairs() refuses anything else. It keeps its own copies of the
// columns in cluster order (pack_clusters() fills them from the store, as
// the production kernel packs its records), so it does not reorder the store.
//
// Sums are taken per particle in a fixed order (list order, then lanes), so
// the results do not depend on the thread count; they differ from the
// production kernel's in the last bits, because the order differs.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/aligned_buffer.hpp"
#include "core/box.hpp"
#include "core/particle_store.hpp"
#include "kernels/features.hpp"
#include "kernels/pair_formulas.hpp"

namespace molten::perf {

inline constexpr int kClusterSize = 4;

// The only feature set the study kernel is compiled for: the standard workload's.
inline constexpr KernelFeatures kClusterFeatures{};

struct ClusterPairList {
  std::size_t clusters = 0;
  // Store index of each slot (kClusterSize per cluster); kFiller where a
  // column's last cluster is not full.
  static constexpr std::uint32_t kFiller = 0xffffffffu;
  std::vector<std::uint32_t> particle_of_slot;
  // Neighbour clusters of cluster c: j_clusters[offsets[c] .. offsets[c + 1]), ascending, c itself included.
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> j_clusters;
  // Whether a cluster's pairs may need the minimum image (it lies near a face).
  std::vector<std::uint8_t> wraps;

  // Per slot, in cluster order: the inputs (pack_clusters; a filler's x, y, z
  // are NaN, so it is outside every cutoff) and the outputs (the kernel).
  AlignedBuffer<double> x, y, z, psi, theta;
  AlignedBuffer<double> fx, fy, fz, heat_rate, n_neighbours;

  [[nodiscard]] std::size_t slots() const { return clusters * kClusterSize; }
  // Pairs the kernel computes: kClusterSize^2 per listed cluster pair.
  [[nodiscard]] double pair_slots() const {
    return static_cast<double>(j_clusters.size()) * kClusterSize * kClusterSize;
  }
  // Bytes of the list proper (the slot map, offsets, entries and flags),
  // without the packed columns, which an engine sorted in cluster order would not copy.
  [[nodiscard]] std::size_t list_bytes() const;
};

// Clusters the store's particles and lists the cluster pairs within
// `list_radius` (the cutoff plus the skin). The positions must lie in the box
// (as after a NeighbourList build), and the kernel must run on them: a
// snapshot, with no drift between build and kernel. Throws
// std::invalid_argument otherwise, for a box not periodic on every axis, or
// for one too small for the minimum image or with too few columns for the radius.
ClusterPairList build_cluster_pairs(const ParticleStore& s, const Box& box, double list_radius);

// Copies x, y, z, psi and theta (which the caller has filled) into the list's cluster order.
void pack_clusters(ClusterPairList& list, const ParticleStore& s);

// Force, heat rate and n_i of every slot, from the packed columns (the
// formulas of kernels/pair_formulas.hpp at four lanes, the production kernel's width when it was measured).
void cluster_pair_kernel(const pair::Constants& c, const Box& box, ClusterPairList& list);

// Pairs a kernel of one particle against clusters would compute, had each
// particle listed only the clusters whose box is within `list_radius` of
// itself (kClusterSize per such cluster): the slots the 1 x 4 variant of the
// scheme would still pay for. Reads the packed positions (call pack_clusters
// first), from which it takes the clusters' boxes again.
double particle_cluster_slots(const ClusterPairList& list, const Box& box, double list_radius);

// Writes the kernel's outputs back to the store's fx, fy, fz, heat_rate and n_neighbours.
void unpack_clusters(const ClusterPairList& list, ParticleStore& s);

}  // namespace molten::perf
