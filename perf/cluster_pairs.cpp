#include "perf/cluster_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "kernels/simd/vec.hpp"

namespace molten::perf {

std::size_t ClusterPairList::list_bytes() const {
  return particle_of_slot.capacity() * sizeof(std::uint32_t) + offsets.capacity() * sizeof(std::uint32_t) +
         j_clusters.capacity() * sizeof(std::uint32_t) + wraps.capacity();
}

namespace {

// A cluster's bounding box as centre and half extent per axis.
struct Bounds {
  double centre[3];
  double half[3];
};

// Each cluster's box around its particles, coordinate(slot, axis) giving
// their positions; fillers are left out.
template <class Coordinate>
std::vector<Bounds> cluster_bounds(const ClusterPairList& l, Coordinate coordinate) {
  std::vector<Bounds> bounds(l.clusters);
  for (std::size_t c = 0; c < l.clusters; ++c) {
    for (int a = 0; a < 3; ++a) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int k = 0; k < kClusterSize; ++k) {
        const std::size_t slot = c * kClusterSize + k;
        if (l.particle_of_slot[slot] == ClusterPairList::kFiller) continue;
        const double v = coordinate(slot, a);
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
      bounds[c].centre[a] = 0.5 * (lo + hi);
      bounds[c].half[a] = 0.5 * (hi - lo);
    }
  }
  return bounds;
}

// The squared distance under the minimum image between box b and the box
// of half extents `half` (zeros: a point) about `centre`.
double box_distance2(const Box& box, const double (&centre)[3], const double (&half)[3], const Bounds& b) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double gap = std::abs(box.minimum_image(b.centre[a] - centre[a], a)) - half[a] - b.half[a];
    if (gap > 0.0) d2 += gap * gap;
  }
  return d2;
}

}  // namespace

ClusterPairList build_cluster_pairs(const ParticleStore& s, const Box& box, double list_radius) {
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic(a)) throw std::invalid_argument("cluster study: the box must be periodic on every axis");
  }
  box.require_minimum_image(list_radius);
  const std::size_t n = s.size();
  const Vec3 lo = box.lo(), len = box.lengths();
  // Columns about one cluster's edge wide: kClusterSize particles per cube of that edge.
  const double edge = std::cbrt(kClusterSize * len.prod() / static_cast<double>(n));
  // Columns a little wider than the edge: on the FCC block, columns exactly
  // one edge wide have their borders on lattice planes, whose jittered
  // particles then fall either side, and the clusters' boxes grow (218 pairs
  // per particle at 32k, against 158 with columns 1.05 edges wide).
  const double target = 1.05 * edge;
  const int cols[2] = {std::max(1, static_cast<int>(len[0] / target)), std::max(1, static_cast<int>(len[1] / target))};
  const double width[2] = {len[0] / cols[0], len[1] / cols[1]};
  const int reach[2] = {static_cast<int>(std::ceil(list_radius / width[0])),
                        static_cast<int>(std::ceil(list_radius / width[1]))};
  if (2 * reach[0] + 1 > cols[0] || 2 * reach[1] + 1 > cols[1]) {
    throw std::invalid_argument("cluster study: the box holds too few columns for the list radius");
  }

  // Each particle's column, a counting sort by column, then z within.
  const double* w[3] = {s.x.data(), s.y.data(), s.z.data()};
  std::vector<std::uint32_t> column(n);
  const std::size_t columns = static_cast<std::size_t>(cols[0]) * cols[1];
  std::vector<std::uint32_t> start(columns + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      if (!(w[a][i] >= lo[a] && w[a][i] <= lo[a] + len[a])) {
        throw std::invalid_argument("cluster study: every position must lie in the box, as after a list build");
      }
    }
    const int cx = std::min(cols[0] - 1, static_cast<int>((w[0][i] - lo[0]) / width[0]));
    const int cy = std::min(cols[1] - 1, static_cast<int>((w[1][i] - lo[1]) / width[1]));
    column[i] = static_cast<std::uint32_t>(cx * cols[1] + cy);
    ++start[column[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> sorted(n);
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[next[column[i]]++] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t c = 0; c < columns; ++c) {
    std::sort(sorted.begin() + start[c], sorted.begin() + start[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return w[2][a] < w[2][b] || (w[2][a] == w[2][b] && a < b); });
  }

  // Clusters: each column's particles in z order, kClusterSize at a time.
  ClusterPairList l;
  std::vector<std::uint32_t> first_cluster(columns + 1, 0);
  for (std::size_t c = 0; c < columns; ++c) {
    first_cluster[c + 1] = first_cluster[c] + (start[c + 1] - start[c] + kClusterSize - 1) / kClusterSize;
  }
  l.clusters = first_cluster[columns];
  l.particle_of_slot.assign(l.slots(), ClusterPairList::kFiller);
  for (std::size_t c = 0; c < columns; ++c) {
    for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
      l.particle_of_slot[std::size_t{first_cluster[c]} * kClusterSize + (k - start[c])] = sorted[k];
    }
  }
  const std::vector<Bounds> bounds =
      cluster_bounds(l, [&](std::size_t slot, int a) { return w[a][l.particle_of_slot[slot]]; });

  // Cluster pairs whose boxes come within the list radius, under the minimum image.
  const double r2_list = list_radius * list_radius;
  l.offsets.assign(l.clusters + 1, 0);
  l.wraps.assign(l.clusters, 0);
  std::vector<std::uint32_t> row;
  for (int cx = 0; cx < cols[0]; ++cx) {
    for (int cy = 0; cy < cols[1]; ++cy) {
      const std::size_t c = static_cast<std::size_t>(cx) * cols[1] + cy;
      for (std::uint32_t ci = first_cluster[c]; ci < first_cluster[c + 1]; ++ci) {
        const Bounds& bi = bounds[ci];
        row.clear();
        // The kernel runs on the positions clustered, all in the box, so only a
        // cluster within the list radius of a face has pairs across it.
        for (int a = 0; a < 3; ++a) {
          if (bi.centre[a] - bi.half[a] - list_radius < lo[a] ||
              bi.centre[a] + bi.half[a] + list_radius > lo[a] + len[a]) {
            l.wraps[ci] = 1;
          }
        }
        for (int ox = -reach[0]; ox <= reach[0]; ++ox) {
          for (int oy = -reach[1]; oy <= reach[1]; ++oy) {
            const int jx = (cx + ox + cols[0]) % cols[0], jy = (cy + oy + cols[1]) % cols[1];
            const std::size_t cj_col = static_cast<std::size_t>(jx) * cols[1] + jy;
            for (std::uint32_t cj = first_cluster[cj_col]; cj < first_cluster[cj_col + 1]; ++cj) {
              if (box_distance2(box, bi.centre, bi.half, bounds[cj]) < r2_list) row.push_back(cj);
            }
          }
        }
        std::sort(row.begin(), row.end());
        l.j_clusters.insert(l.j_clusters.end(), row.begin(), row.end());
        l.offsets[ci + 1] = static_cast<std::uint32_t>(row.size());
      }
    }
  }
  std::partial_sum(l.offsets.begin(), l.offsets.end(), l.offsets.begin());
  l.j_clusters.shrink_to_fit();

  for (AlignedBuffer<double>* b : {&l.x, &l.y, &l.z, &l.psi, &l.theta, &l.fx, &l.fy, &l.fz, &l.heat_rate,
                                   &l.n_neighbours}) {
    b->resize(l.slots());
  }
  return l;
}

void pack_clusters(ClusterPairList& l, const ParticleStore& s) {
  const std::size_t slots = l.slots();
  const std::uint32_t* p = l.particle_of_slot.data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    const bool filler = p[k] == ClusterPairList::kFiller;
    const std::size_t i = filler ? 0 : p[k];
    l.x[k] = filler ? nan : s.x[i];
    l.y[k] = filler ? nan : s.y[i];
    l.z[k] = filler ? nan : s.z[i];
    l.psi[k] = filler ? 0.0 : s.psi[i];
    l.theta[k] = filler ? 0.0 : s.theta[i];
  }
}

double particle_cluster_slots(const ClusterPairList& l, const Box& box, double list_radius) {
  constexpr int C = kClusterSize;
  const double* col[3] = {l.x.data(), l.y.data(), l.z.data()};
  const std::vector<Bounds> bounds = cluster_bounds(l, [&](std::size_t slot, int a) { return col[a][slot]; });
  double slots = 0.0;
  for (std::size_t ci = 0; ci < l.clusters; ++ci) {
    for (int k = 0; k < C; ++k) {
      const std::size_t si = ci * C + k;
      if (l.particle_of_slot[si] == ClusterPairList::kFiller) continue;
      const double p[3] = {l.x[si], l.y[si], l.z[si]}, zero_half[3] = {0.0, 0.0, 0.0};
      for (std::uint32_t e = l.offsets[ci]; e < l.offsets[ci + 1]; ++e) {
        if (box_distance2(box, p, zero_half, bounds[l.j_clusters[e]]) < list_radius * list_radius) slots += C;
      }
    }
  }
  return slots;
}

void unpack_clusters(const ClusterPairList& l, ParticleStore& s) {
  const std::size_t slots = l.slots();
  const std::uint32_t* p = l.particle_of_slot.data();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < slots; ++k) {
    if (p[k] == ClusterPairList::kFiller) continue;
    s.fx[p[k]] = l.fx[k];
    s.fy[p[k]] = l.fy[k];
    s.fz[p[k]] = l.fz[k];
    s.heat_rate[p[k]] = l.heat_rate[k];
    s.n_neighbours[p[k]] = l.n_neighbours[k];
  }
}

namespace {

using Vec = simd::Vec<kClusterSize>;
using Mask = simd::Mask<kClusterSize>;

Vec load(const double* p) {
  Vec v;
  __builtin_memcpy(&v.v, p, sizeof(v.v));
  return v;
}

// All lanes but `lane`: the self pair's exclusion in a cluster's own entry.
Mask all_but(int lane) {
  Mask m;
  for (int l = 0; l < kClusterSize; ++l) m.m[l] = l == lane ? 0 : -1;
  return m;
}

// One i-cluster against its list: kClusterSize particles, each against the
// four lanes of every listed cluster.
template <bool Wrap>
__attribute__((always_inline)) inline void cluster_row(const pair::Constants& c, const pair::ConstantsIn<Vec>& cv,
                                                       const Box& box, ClusterPairList& l, std::size_t ci) {
  constexpr KernelFeatures F = kClusterFeatures;
  constexpr int C = kClusterSize;
  const pair::GeometryIn<Vec>& g = cv.geometry;
  const Vec Lx = box.image_length(0), Ly = box.image_length(1), Lz = box.image_length(2);
  const Vec iLx = box.inverse_image_length(0), iLy = box.inverse_image_length(1), iLz = box.inverse_image_length(2);
  const double *x = l.x.data(), *y = l.y.data(), *z = l.z.data(), *psi = l.psi.data(), *theta = l.theta.data();
  const std::size_t si = ci * C;
  Vec xi[C], yi[C], zi[C], psi_i[C], theta_i[C];
  Vec fx[C], fy[C], fz[C], heat[C], members[C];
  for (int a = 0; a < C; ++a) {
    xi[a] = x[si + a], yi[a] = y[si + a], zi[a] = z[si + a], psi_i[a] = psi[si + a], theta_i[a] = theta[si + a];
    fx[a] = 0.0, fy[a] = 0.0, fz[a] = 0.0, heat[a] = 0.0, members[a] = 0.0;
  }
  Mask every;
  for (int k = 0; k < C; ++k) every.m[k] = -1;
  Mask self[C];
  for (int a = 0; a < C; ++a) self[a] = all_but(a);

  for (std::uint32_t e = l.offsets[ci]; e < l.offsets[ci + 1]; ++e) {
    const std::size_t sj = std::size_t{l.j_clusters[e]} * C;
    const bool own = l.j_clusters[e] == ci;
    const Vec xj = load(x + sj), yj = load(y + sj), zj = load(z + sj), psi_j = load(psi + sj),
              theta_j = load(theta + sj);
    // Unrolled, so that the accumulators stay in registers.
#pragma GCC unroll 4
    for (int a = 0; a < C; ++a) {
      Vec dx = xj - xi[a], dy = yj - yi[a], dz = zj - zi[a];
      if constexpr (Wrap) {
        dx -= Lx * simd::round_nearest(dx * iLx);
        dy -= Ly * simd::round_nearest(dy * iLy);
        dz -= Lz * simd::round_nearest(dz * iLz);
      }
      const Vec r2 = dx * dx + dy * dy + dz * dz;
      const Mask inside = (r2 < g.cutoff2) & (own ? self[a] : every);
      members[a] = simd::select(inside, members[a] + 1.0, members[a]);
      const Vec depth = pair::depth(psi_i[a], psi_j, cv.two_h_e_o, cv.inv_2h);
      const pair::PairTermsIn<Vec> t = pair::thermoelastic_terms<F.exponents, F.weight, F.validity>(r2, depth, g, cv);
      fx[a] = simd::select(inside, fx[a] + t.force_over_r * dx, fx[a]);
      fy[a] = simd::select(inside, fy[a] + t.force_over_r * dy, fy[a]);
      fz[a] = simd::select(inside, fz[a] + t.force_over_r * dz, fz[a]);
      heat[a] = simd::select(inside, heat[a] + pair::heat_term(theta_i[a], theta_j, r2), heat[a]);
    }
  }
  for (int a = 0; a < C; ++a) {
    const double m = simd::horizontal_sum(members[a]);
    l.fx[si + a] = simd::horizontal_sum(fx[a]);
    l.fy[si + a] = simd::horizontal_sum(fy[a]);
    l.fz[si + a] = simd::horizontal_sum(fz[a]);
    l.heat_rate[si + a] = m > 0.0 ? c.heat_factor * simd::horizontal_sum(heat[a]) / m : 0.0;
    l.n_neighbours[si + a] = m;
  }
}

}  // namespace

void cluster_pair_kernel(const pair::Constants& c, const Box& box, ClusterPairList& l) {
  const pair::ConstantsIn<Vec> cv = c.as<Vec>();
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t ci = 0; ci < l.clusters; ++ci) {
    if (l.wraps[ci]) {
      cluster_row<true>(c, cv, box, l, ci);
    } else {
      cluster_row<false>(c, cv, box, l, ci);
    }
  }
}

}  // namespace molten::perf
