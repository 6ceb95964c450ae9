#include "kernels/dispatch.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "core/streaming_pass.hpp"
#include "kernels/parallel/kernel_table.hpp"

namespace molten {

KernelFeatures select_features(const PairModel& model, KernelRequest request, bool psi_constant_zero,
                               bool per_particle_conductivity) {
  const Material& p = model.material;
  KernelFeatures f;
  f.force = request.force;
  f.heat = request.heat;
  f.energy = request.energy && request.force;
  f.thermoelastic = request.heat || !psi_constant_zero;
  f.weight = p.weight;
  f.exponents = p.m == 2 && p.n == 4 ? Exponents::m2n4 : Exponents::general;
  f.norm = model.heat_scaling == HeatScaling::symmetric ? HeatNorm::symmetric : HeatNorm::per_particle;
  f.damping = model.pair_damping > 0.0;
  f.validity = p.validity;
  f.pairing = model.mixed_pairs() ? Pairing::mixed : Pairing::uniform;
  f.conduction = conduction_for(model, per_particle_conductivity);
  f.heat_weight = model.heat_weight;
  f.precision = request.precision;
  if (f.precision == Precision::mixed && (f.extended() || !mixed_precision_covers(model))) {
    throw std::invalid_argument(std::string("precision = \"mixed\": ") + kMixedPrecisionCovers +
                                "; this model needs double precision");
  }
  return canonical(f);
}

ParallelPairKernel::ParallelPairKernel(const PairModel& model)
    : model_(model), constants_(pair::Constants::from(model)), mixing_(pair::MixingTable::from(model)) {
  model_.validate();
}

ParallelPairKernel::Choice ParallelPairKernel::choose(KernelFeatures features, ParticleStore& store) const {
  // The capacity is the store's to say (update_temperatures), not the caller's.
  features.capacity = Capacity::per_particle;
  features = canonical(features);
  if (!features.heat) return {features, std::nullopt};
  const std::optional<double> capacity = update_temperatures(model_, store);
  KernelFeatures uniform = features;
  uniform.capacity = Capacity::uniform;
  if (!capacity || canonical(uniform) != uniform) return {features, std::nullopt};
  return {uniform, capacity};
}

KernelResult ParallelPairKernel::operator()(KernelFeatures features, const Box& box, const NeighbourList& list,
                                            ParticleStore& store) const {
  features.capacity = Capacity::per_particle;
  features = canonical(features);
  if (parallel::find_kernel(features) == nullptr) {
    throw std::logic_error(features.force || features.heat
                               ? "dispatch: no kernel is compiled for this feature set (the extended physics needs "
                                 "the cubic weight and the seed or dimension heat scaling)"
                               : "dispatch: no kernel computes neither force nor heat");
  }
  if (list.size() != store.size()) throw std::logic_error("dispatch: neighbour list is out of date");
  if (features.heat && features.conduction == Conduction::per_particle && !store.has_conductivity()) {
    throw std::logic_error("dispatch: per-particle conduction needs the store's conductivity column");
  }
  const Choice choice = choose(features, store);
  if (features.heat && features.norm == HeatNorm::symmetric) parallel::count_neighbours(constants_, box, list, store);
  pair::Constants c = constants_;
  if (choice.capacity) c.heat_factor /= *choice.capacity;  // the uniform kernel's heat sum runs on psi
  return parallel::find_kernel(choice.features)(c, mixing_, box, list, store);
}

std::optional<double> update_temperatures(const PairModel& model, ParticleStore& store) {
  const std::size_t n = store.size();
  if (n == 0) return std::nullopt;
  const double* psi = store.psi.data();
  const double* mass = store.mass.data();
  double* theta = store.theta.data();
  // The capacities are compared as they are written: no pass of their own.
  int differs = 0;
  if (store.has_specific_heat()) {
    const double* sigma = store.specific_heat.data();
    const double c0 = sigma[0] * mass[0];
#pragma omp parallel for simd schedule(static) reduction(| : differs) if(parallel : streams_in_parallel(n))
    for (std::size_t i = 0; i < n; ++i) {
      theta[i] = pair::temperature(psi[i], sigma[i], mass[i]);
      differs |= static_cast<int>(sigma[i] * mass[i] != c0);
    }
    return differs != 0 ? std::nullopt : std::optional<double>(c0);
  }
  const double sigma = model.material.specific_heat, m0 = mass[0];
#pragma omp parallel for simd schedule(static) reduction(| : differs) if(parallel : streams_in_parallel(n))
  for (std::size_t i = 0; i < n; ++i) {
    theta[i] = pair::temperature(psi[i], sigma, mass[i]);
    differs |= static_cast<int>(mass[i] != m0);
  }
  return differs != 0 ? std::nullopt : std::optional<double>(sigma * m0);
}

}  // namespace molten
