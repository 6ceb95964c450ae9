#pragma once
// The one place where a scene's needs become a kernel: features are chosen
// from the model and the state once per run, the kernel pointer once per call,
// never inside a pair loop.

#include <optional>

#include "core/box.hpp"
#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"
#include "kernels/features.hpp"
#include "kernels/kernel_result.hpp"
#include "kernels/pair_formulas.hpp"
#include "kernels/pair_model.hpp"

namespace molten {

// What the caller needs from one evaluation.
struct KernelRequest {
  bool force = true;
  bool heat = true;
  bool energy = false;
  Precision precision = Precision::fp64;  // mixed: for the plain physics only (features.hpp)
};

// The canonical feature set for a model and request. `psi_constant_zero` says
// every psi is zero and stays so (no heat), which lets the kernel skip psi;
// `per_particle_conductivity` says the store has a k_i column. Throws
// std::invalid_argument for mixed precision with physics it is not compiled for.
KernelFeatures select_features(const PairModel& model, KernelRequest request, bool psi_constant_zero,
                               bool per_particle_conductivity = false);

// Runs the parallel path for a model: fills the theta column before a heat
// kernel, runs the n_i pass the symmetric norm needs, then the kernel, the
// Capacity::uniform one where the temperatures pass found one capacity.
class ParallelPairKernel {
 public:
  explicit ParallelPairKernel(const PairModel& model);

  KernelResult operator()(KernelFeatures features, const Box& box, const NeighbourList& list,
                          ParticleStore& store) const;

  // The kernel operator() picks for `features` at this state: the canonical
  // set with the capacity the temperatures pass finds (which fills theta, as
  // every heat evaluation does), and that capacity where it is one.
  struct Choice {
    KernelFeatures features;
    std::optional<double> capacity;  // set where features.capacity is Capacity::uniform
  };
  Choice choose(KernelFeatures features, ParticleStore& store) const;

  [[nodiscard]] const PairModel& model() const { return model_; }
  [[nodiscard]] const pair::Constants& constants() const { return constants_; }
  [[nodiscard]] const pair::MixingTable& mixing() const { return mixing_; }

 private:
  PairModel model_;
  pair::Constants constants_;
  pair::MixingTable mixing_;
};

// theta_i = psi_i / (sigma_i m_i), eq. 6.5, into the theta column (parallel).
// Returns the heat capacity sigma m when every particle's is exactly equal to
// the first's, nullopt when one differs (or is NaN) or the store is empty.
std::optional<double> update_temperatures(const PairModel& model, ParticleStore& store);

}  // namespace molten
