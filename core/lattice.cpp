#include "lattice.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "random.hpp"

namespace molten {
namespace {

struct UnitCell {
  Vec3 edges;                 // cell side lengths in units of r_o
  std::vector<Vec3> basis;    // fractional coordinates
};

UnitCell unit_cell(LatticeKind kind) {
  switch (kind) {
    case LatticeKind::fcc: {
      const double a = std::sqrt(2.0);
      return {{a, a, a}, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}};
    }
    case LatticeKind::hcp:
      // A layer at z = 0, B layer at z = c/2 over the A layer's triangle centres.
      return {{1.0, std::sqrt(3.0), std::sqrt(8.0 / 3.0)},
              {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 5.0 / 6.0, 0.5}, {0, 1.0 / 3.0, 0.5}}};
    case LatticeKind::hex_sheet:
      return {{1.0, std::sqrt(3.0), 0.0}, {{0, 0, 0}, {0.5, 0.5, 0}}};
  }
  throw std::invalid_argument("lattice: unknown kind");
}

void check(const LatticeSpec& spec) {
  const int nz = spec.kind == LatticeKind::hex_sheet ? 1 : spec.cells[2];
  if (spec.cells[0] < 1 || spec.cells[1] < 1 || nz < 1) throw std::invalid_argument("lattice: cells must be >= 1");
  if (!(spec.spacing > 0.0)) throw std::invalid_argument("lattice: spacing must be positive");
  if (!(spec.mass > 0.0)) throw std::invalid_argument("lattice: mass must be positive");
  if (!(spec.jitter >= 0.0)) throw std::invalid_argument("lattice: jitter must be >= 0");
}

}  // namespace

std::size_t lattice_count(const LatticeSpec& spec) {
  check(spec);
  const std::size_t nz = spec.kind == LatticeKind::hex_sheet ? 1 : static_cast<std::size_t>(spec.cells[2]);
  return unit_cell(spec.kind).basis.size() * static_cast<std::size_t>(spec.cells[0]) *
         static_cast<std::size_t>(spec.cells[1]) * nz;
}

std::size_t add_lattice(ParticleStore& store, const LatticeSpec& spec) {
  const std::size_t count = lattice_count(spec);
  const UnitCell cell = unit_cell(spec.kind);
  const bool sheet = spec.kind == LatticeKind::hex_sheet;
  const int nz = sheet ? 1 : spec.cells[2];
  const Vec3 edge = cell.edges * spec.spacing;

  const std::size_t first = store.size();
  store.resize(first + count);
  Random rng(spec.seed);
  std::size_t i = first;
  for (int cz = 0; cz < nz; ++cz) {
    for (int cy = 0; cy < spec.cells[1]; ++cy) {
      for (int cx = 0; cx < spec.cells[0]; ++cx) {
        for (const Vec3& b : cell.basis) {
          Vec3 p = spec.origin + Vec3((cx + b[0]) * edge[0], (cy + b[1]) * edge[1], (cz + b[2]) * edge[2]);
          if (spec.jitter > 0.0) {
            p[0] += rng.uniform(-spec.jitter, spec.jitter);
            p[1] += rng.uniform(-spec.jitter, spec.jitter);
            if (!sheet) p[2] += rng.uniform(-spec.jitter, spec.jitter);
          }
          store.x[i] = p[0], store.y[i] = p[1], store.z[i] = p[2];
          store.mass[i] = spec.mass;
          store.psi[i] = spec.psi;
          store.material[i] = spec.material;
          ++i;
        }
      }
    }
  }
  return count;
}

Box lattice_box(const LatticeSpec& spec) {
  check(spec);
  const UnitCell cell = unit_cell(spec.kind);
  const bool sheet = spec.kind == LatticeKind::hex_sheet;
  Vec3 extent(cell.edges[0] * spec.cells[0], cell.edges[1] * spec.cells[1],
              sheet ? 1.0 : cell.edges[2] * spec.cells[2]);
  extent *= spec.spacing;
  Vec3 lo = spec.origin;
  if (sheet) lo[2] -= 0.5 * extent[2];
  return Box(lo, lo + extent, {true, true, !sheet});
}

}  // namespace molten
