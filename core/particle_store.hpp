#pragma once
// The particle store: one structure-of-arrays column per per-particle quantity.
//
// Layout (docs/data-layout.md has the full table):
//   every column is an AlignedBuffer: 64-byte aligned, capacity padded to a
//   whole cache line, padding zero. Index i is the same particle in every
//   column; ids survive reordering by permute().
//
// Who writes what, and when:
//   x, y, z        integrator drift; neighbour list wraps them into a periodic box at a rebuild
//   vx, vy, vz     integrator kicks
//   fx, fy, fz     force kernels (overwritten, never accumulated across calls)
//   psi            integrator heat update (forward Euler, eq. 6.6)
//   heat_rate      heat kernels: d psi / dt of eq. 6.6-6.7 (overwritten)
//   theta          update_temperatures, just before a heat kernel: psi / (sigma m) (eq. 6.5);
//                  not read by the hand-vectorised kernels where every particle has the same sigma m
//   n_neighbours   kernels: n_i = |N_i| (eq. 6.7)
//   pair_records   the parallel kernel, at its start: x, y, z, psi of each particle as one record, so
//                  that it loads a block of neighbours' data one record each (kernels/parallel/pair_kernel_vec.hpp);
//                  the damped kernels also vx, vy, vz, theta as a second record (pair_record_doubles());
//                  not resized or permuted with the other columns
//   mass, material, id, specific_heat, conductivity: set up by the scene; only permute() moves them.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "aligned_buffer.hpp"
#include "box.hpp"

namespace molten {

using ParticleId = std::int64_t;

// Columns that exist only when a scene asks for them.
struct OptionalColumns {
  bool specific_heat = false;  // per-particle sigma_i (else the material's)
  bool conductivity = false;   // per-particle k_i (else the material's)
};

// The layout of ParticleStore::pair_records, for the kernel that packs and
// reads them and for the memory estimate: a record of kPairRecordWidth doubles
// per particle, x, y, z, psi at [4i, 4i + 4); with pair damping a second
// record, vx, vy, vz, theta, at [4n + 4i, 4n + 4i + 4), after all the first.
inline constexpr std::size_t kPairRecordWidth = 4;
constexpr std::size_t pair_record_doubles(std::size_t n, bool damped) {
  return (damped ? 2 : 1) * kPairRecordWidth * n;
}
constexpr std::size_t second_pair_records_at(std::size_t n) { return kPairRecordWidth * n; }

struct ParticleInit {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double mass = 1.0;
  double psi = 0.0;
  std::int32_t material = 0;
};

class ParticleStore {
 public:
  ParticleStore() = default;
  explicit ParticleStore(OptionalColumns optional) : optional_(optional) {}

  [[nodiscard]] std::size_t size() const { return x.size(); }
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] const OptionalColumns& optional_columns() const { return optional_; }
  [[nodiscard]] bool has_specific_heat() const { return optional_.specific_heat; }
  [[nodiscard]] bool has_conductivity() const { return optional_.conductivity; }

  // Appends one particle with the next free id; returns its index.
  std::size_t add(const ParticleInit& p);
  // Grows or shrinks every column to n particles; new particles get fresh ids.
  void resize(std::size_t n);

  // After ids were written straight into the id column (a file reader), makes
  // the next add() or resize() hand out ids above every id present.
  void sync_next_id();

  // Reorders every column: new index i holds the particle that was at order[i].
  // `order` must be a permutation of 0..size()-1.
  void permute(std::span<const std::uint32_t> order);

  [[nodiscard]] Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  [[nodiscard]] Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  [[nodiscard]] Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  // Index of the particle with this id, or nullopt; O(N).
  [[nodiscard]] std::optional<std::size_t> find(ParticleId pid) const;
  // Bytes held by all columns (capacity, not size).
  [[nodiscard]] std::size_t bytes() const;

  AlignedBuffer<double> x, y, z;
  AlignedBuffer<double> vx, vy, vz;
  AlignedBuffer<double> fx, fy, fz;
  AlignedBuffer<double> mass;
  AlignedBuffer<double> psi;
  AlignedBuffer<double> heat_rate;
  AlignedBuffer<double> theta;
  AlignedBuffer<double> n_neighbours;
  AlignedBuffer<std::int32_t> material;
  AlignedBuffer<ParticleId> id;
  AlignedBuffer<double> specific_heat;  // empty unless optional_columns().specific_heat
  AlignedBuffer<double> conductivity;   // empty unless optional_columns().conductivity
  AlignedBuffer<double> pair_records;   // pair_record_doubles(size(), damped), scratch of the parallel kernel

 private:
  template <class Self, class F>
  static void for_each_column(Self& self, F&& f);

  OptionalColumns optional_;
  ParticleId next_id_ = 0;
};

}  // namespace molten
