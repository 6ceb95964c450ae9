#pragma once
// Compile-time kernel features. A scene's needs map to one KernelFeatures value
// (dispatch.hpp); each valid value is a separate instantiation of the parallel
// kernel, so a scene without heat runs a kernel with no heat code in it.

#include <cstdint>

#include "pair_model.hpp"

namespace molten {

enum class Exponents { m2n4, general };      // m = 2, n = 4 needs no square root for the shape
enum class HeatNorm { per_particle, symmetric };  // 1/n_i, or 2/(n_i + n_j) (needs n_j first)
// Where a pair's coefficients come from: the model's one material, or a table
// of material pairs (several materials, or thermal expansion 6.15 scaling r_o with psi).
enum class Pairing { uniform, mixed };
// k_ij of eq. 6.7: the material's k, the harmonic mean of per-particle k_i, or d^T K d / r^2.
enum class Conduction { uniform, per_particle, tensor };
// The pair arithmetic: double throughout, or mixed: positions, differences,
// membership and every sum in double, the pair's potential, weight and heat
// term in float (docs/tradeoff.md measures what it costs in accuracy).
enum class Precision { fp64, mixed };
// The heat capacity sigma_i m_i of eq. 6.5: per particle, or one C shared by
// every particle. Then theta_j - theta_i = (psi_j - psi_i) / C: the heat sum
// runs on the psi the records already bring, the caller folds 1/C into
// heat_factor, and no theta is gathered. ParallelPairKernel picks it from the
// store at every call (update_temperatures), whatever the caller asked;
// compiled for the plain physics without damping (canonical()).
enum class Capacity { per_particle, uniform };

struct KernelFeatures {
  bool force = true;          // forces on particles
  bool heat = true;           // d psi / dt (eq. 6.7)
  bool energy = false;        // potential-energy tally
  bool thermoelastic = true;  // e_ij depends on psi (eq. 6.13); off only when psi is zero and stays so
  WeightKind weight = WeightKind::cubic;
  Exponents exponents = Exponents::m2n4;
  HeatNorm norm = HeatNorm::per_particle;
  bool damping = false;       // pair damping along bonds (reads velocities)
  Validity validity = Validity::error;  // the e_ij <= 0 branch (only with thermoelastic)
  // The extended physics (docs/model.md). Its kernels are compiled for the
  // cubic weight and the per-particle norm only: see instantiable().
  Pairing pairing = Pairing::uniform;
  Conduction conduction = Conduction::uniform;
  HeatWeight heat_weight = HeatWeight::full;
  // Mixed-precision kernels exist for the plain physics without the energy tally
  // (energies are always summed by the double kernel): see instantiable().
  Precision precision = Precision::fp64;
  Capacity capacity = Capacity::per_particle;

  [[nodiscard]] constexpr bool extended() const {
    return pairing != Pairing::uniform || conduction != Conduction::uniform || heat_weight != HeatWeight::full;
  }
  constexpr bool operator==(const KernelFeatures&) const = default;
};

// Whether the mixed-precision kernels cover a model: one material without
// expansion, no conductivity tensor, the full heat sum.
inline bool mixed_precision_covers(const PairModel& model) {
  return !model.mixed_pairs() && !model.material.conductivity_tensor && model.heat_weight == HeatWeight::full;
}
// What every refusal of mixed precision says it covers.
inline constexpr const char* kMixedPrecisionCovers =
    "the mixed-precision kernels cover one material without expansion, with one scalar k and the full heat sum";

// How k_ij is formed for a model whose store has (or lacks) a per-particle k column.
inline Conduction conduction_for(const PairModel& model, bool per_particle_column) {
  if (model.material.conductivity_tensor) return Conduction::tensor;
  return per_particle_column ? Conduction::per_particle : Conduction::uniform;
}

// The one representative of each group of equivalent feature sets: fields a
// kernel does not use are set to their defaults, so they are instantiated once.
constexpr KernelFeatures canonical(KernelFeatures f) {
  if (!f.force) {
    f.energy = false;
    f.thermoelastic = false;
    f.weight = WeightKind::cubic;
    f.exponents = Exponents::m2n4;
    f.damping = false;
  }
  if (!f.heat) {
    f.norm = HeatNorm::per_particle;
    f.conduction = Conduction::uniform;
    f.heat_weight = HeatWeight::full;
  }
  if (f.heat && f.force) f.thermoelastic = true;
  if (!f.thermoelastic) f.validity = Validity::error;
  if (f.energy) f.precision = Precision::fp64;
  // The damped rows read theta with the velocities, from their second record
  // (pair_kernel_vec.hpp), so a uniform capacity would spare them nothing.
  if (!f.heat || f.extended() || f.damping) f.capacity = Capacity::per_particle;
  return f;
}

// The feature sets the hand-vectorised parallel kernel serves
// (kernels/parallel/pair_kernel_vec.hpp): one material (no per-pair table),
// one scalar k, the full heat sum, in double or in mixed precision. The
// extended physics runs the omp simd loop.
constexpr bool hand_vectorised(KernelFeatures f) { return !f.extended(); }
// Whether its rows read each neighbour's velocity and theta from the second
// pair records (ParticleStore::pair_records) as well as the first.
constexpr bool reads_second_records(KernelFeatures f) { return f.force && f.damping && hand_vectorised(f); }

constexpr bool instantiable(KernelFeatures f) {
  if (!(f.force || f.heat) || canonical(f) != f) return false;
  if (f.precision == Precision::mixed) return !f.extended();
  return !f.extended() || (f.weight == WeightKind::cubic && f.norm == HeatNorm::per_particle);
}

// Dense index over the combinations of the fields before `pairing`, for the
// dispatch table (the extended fields and the precision pick one of several such tables).
inline constexpr std::uint32_t kFeatureCombinations = 768;

constexpr std::uint32_t feature_index(KernelFeatures f) {
  return static_cast<std::uint32_t>(f.force) | static_cast<std::uint32_t>(f.heat) << 1 |
         static_cast<std::uint32_t>(f.energy) << 2 | static_cast<std::uint32_t>(f.thermoelastic) << 3 |
         static_cast<std::uint32_t>(f.weight == WeightKind::none) << 4 |
         static_cast<std::uint32_t>(f.exponents == Exponents::general) << 5 |
         static_cast<std::uint32_t>(f.norm == HeatNorm::symmetric) << 6 | static_cast<std::uint32_t>(f.damping) << 7 |
         static_cast<std::uint32_t>(f.validity) << 8;
}

constexpr KernelFeatures features_from_index(std::uint32_t i, KernelFeatures extended = {}) {
  KernelFeatures f = extended;
  f.force = (i & 1u) != 0;
  f.heat = (i & 2u) != 0;
  f.energy = (i & 4u) != 0;
  f.thermoelastic = (i & 8u) != 0;
  f.weight = (i & 16u) != 0 ? WeightKind::none : WeightKind::cubic;
  f.exponents = (i & 32u) != 0 ? Exponents::general : Exponents::m2n4;
  f.norm = (i & 64u) != 0 ? HeatNorm::symmetric : HeatNorm::per_particle;
  f.damping = (i & 128u) != 0;
  f.validity = static_cast<Validity>((i >> 8) & 3u);
  return f;
}

static_assert(feature_index(features_from_index(177)) == 177);
static_assert(feature_index(features_from_index(689)) == 689);

}  // namespace molten
