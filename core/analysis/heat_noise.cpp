#include "analysis/heat_noise.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "lattice.hpp"
#include "kernels/dispatch.hpp"
#include "neighbour_list.hpp"

namespace molten::analysis {
namespace {

struct Accumulator {
  double n_sum = 0.0, n_sq = 0.0, count = 0.0, noise_sq = 0.0;
  double n_min = 1e300, n_max = -1e300;
  long snapshots = 0;

  void add(const ParticleStore& s, double q) {
    // Least squares for d psi/dt ~ a sin(q x) + b cos(q x) + c.
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Eigen::Vector3d basis(std::sin(q * s.x[i]), std::cos(q * s.x[i]), 1.0);
      normal += basis * basis.transpose();
      rhs += basis * s.heat_rate[i];
      n_sum += s.n_neighbours[i];
      n_sq += s.n_neighbours[i] * s.n_neighbours[i];
      n_min = std::min(n_min, s.n_neighbours[i]);
      n_max = std::max(n_max, s.n_neighbours[i]);
      count += 1.0;
    }
    const Eigen::Vector3d fit = normal.ldlt().solve(rhs);
    double residual = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double model = fit[0] * std::sin(q * s.x[i]) + fit[1] * std::cos(q * s.x[i]) + fit[2];
      residual += (s.heat_rate[i] - model) * (s.heat_rate[i] - model);
    }
    const double amplitude = std::hypot(fit[0], fit[1]);
    noise_sq += residual / static_cast<double>(s.size()) / (amplitude * amplitude);
    ++snapshots;
  }

  [[nodiscard]] HeatSumStatistics result() const {
    HeatSumStatistics r;
    r.n_mean = n_sum / count;
    r.n_std = std::sqrt(std::max(0.0, n_sq / count - r.n_mean * r.n_mean));
    r.n_min = n_min;
    r.n_max = n_max;
    r.rate_noise = std::sqrt(noise_sq / static_cast<double>(snapshots));
    return r;
  }
};

// One evaluation of the heat sum with `weight` on a snapshot carrying the mode.
void evaluate_heat(ParticleStore& s, const Box& box, PairModel model, HeatWeight weight) {
  model.heat_weight = weight;
  NeighbourList list(model.cutoff(), {0.0, 0});
  list.build(s, box);
  const ParallelPairKernel kernel(model);
  kernel(select_features(model, {false, true, false}, false), box, list, s);
}

}  // namespace

HeatNoise measure_heat_noise(const HeatNoiseSettings& settings) {
  PairModel model;
  model.material.r_b = settings.r_b;
  model.heat_scaling = HeatScaling::dimension;
  Accumulator full, smooth;
  HeatNoise out;
  double u2 = 0.0, count = 0.0;
  for (int sample = 1; sample <= settings.samples; ++sample) {
    LatticeSpec spec;
    spec.cells = {settings.cells, settings.cells, settings.cells};
    spec.jitter = settings.displacement;
    spec.seed = static_cast<std::uint64_t>(sample);
    ParticleStore warm;
    add_lattice(warm, spec);
    LatticeSpec perfect = spec;
    perfect.jitter = 0.0;
    ParticleStore lattice;
    add_lattice(lattice, perfect);
    const Box box = lattice_box(spec);
    const double q = 2.0 * std::numbers::pi / box.lengths()[0];
    for (std::size_t i = 0; i < warm.size(); ++i) {
      u2 += box.minimum_image(warm.position(i) - lattice.position(i)).squaredNorm();
      count += 1.0;
      warm.psi[i] = 1.0 + 0.1 * std::sin(q * lattice.x[i]);
    }
    ParticleStore other = warm;
    evaluate_heat(warm, box, model, HeatWeight::full);
    evaluate_heat(other, box, model, HeatWeight::smooth);
    full.add(warm, q);
    smooth.add(other, q);
  }
  out.full = full.result();
  out.smooth = smooth.result();
  out.rms_displacement = std::sqrt(u2 / count);
  return out;
}

}  // namespace molten::analysis
