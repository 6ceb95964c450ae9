#include "perf/workload.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "core/random.hpp"
#include "kernels/dispatch.hpp"

namespace molten::perf {

double Workload::bytes_per_particle() const {
  return static_cast<double>(store.bytes() + list.bytes()) / particles();
}

Workload make_workload(int cells, const WorkloadParameters& p) {
  Workload w;
  w.cells = cells;
  w.spec.kind = LatticeKind::fcc;
  w.spec.cells = {cells, cells, cells};
  w.spec.spacing = 1.0;
  w.spec.jitter = p.jitter;
  w.spec.seed = p.seed;
  w.box = lattice_box(w.spec);
  w.neighbours.skin = p.skin;
  add_lattice(w.store, w.spec);

  // A smooth field, periodic in the box, between 0 and 2 psi_mean.
  const Vec3 lo = w.box.lo();
  const Vec3 len = w.box.lengths();
  const double two_pi = 2.0 * std::numbers::pi;
  Random rng(p.seed + 1);
  const std::size_t n = w.store.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (w.store.x[i] - lo[0]) / len[0], v = (w.store.y[i] - lo[1]) / len[1];
    w.store.psi[i] = p.psi_mean * (1.0 + std::sin(two_pi * u) * std::cos(two_pi * v));
    w.store.vx[i] = rng.uniform(-p.velocity, p.velocity);
    w.store.vy[i] = rng.uniform(-p.velocity, p.velocity);
    w.store.vz[i] = rng.uniform(-p.velocity, p.velocity);
  }
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += w.store.velocity(i);
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    w.store.vx[i] -= mean[0];
    w.store.vy[i] -= mean[1];
    w.store.vz[i] -= mean[2];
  }

  // The first build wraps, sorts the store along the cell grid and lists.
  w.list = NeighbourList(w.model.cutoff(), w.neighbours);
  w.list.build(w.store, w.box);

  // One fused call fills n_i; its sum is the number of useful pairs.
  const ParallelPairKernel kernel(w.model);
  kernel(select_features(w.model, {true, true, false}, false), w.box, w.list, w.store);
  double useful = 0.0;
  for (std::size_t i = 0; i < n; ++i) useful += w.store.n_neighbours[i];
  w.useful_pairs = static_cast<std::size_t>(useful);
  return w;
}

namespace {

std::map<int, std::unique_ptr<Workload>>& workload_cache() {
  static std::map<int, std::unique_ptr<Workload>> cache;
  return cache;
}

std::map<int, std::unique_ptr<reference::NeighbourSets>>& sets_cache() {
  static std::map<int, std::unique_ptr<reference::NeighbourSets>> cache;
  return cache;
}

}  // namespace

Workload& standard_workload(int cells) {
  auto& cache = workload_cache();
  auto it = cache.find(cells);
  if (it == cache.end()) it = cache.emplace(cells, std::make_unique<Workload>(make_workload(cells))).first;
  return *it->second;
}

const reference::NeighbourSets& reference_sets(int cells) {
  auto& cache = sets_cache();
  auto it = cache.find(cells);
  if (it == cache.end()) {
    const NeighbourList& list = standard_workload(cells).list;
    auto sets = std::make_unique<reference::NeighbourSets>(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto& row = (*sets)[i];
      row.assign(list.row(i), list.row(i) + list.count(i));
      std::sort(row.begin(), row.end());  // NeighbourSets rows are ascending
    }
    it = cache.emplace(cells, std::move(sets)).first;
  }
  return *it->second;
}

}  // namespace molten::perf
