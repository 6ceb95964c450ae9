// Analysis against exact answers: the spectral heat solver (eq. 6.4) against a
// decaying Fourier mode, grid transfer, the structure factor of perfect
// lattices, crystallinity and bond order, and the particle heat model (eq.
// 6.6-6.7) against the continuum.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/analysis/bonds.hpp"
#include "core/analysis/continuum_check.hpp"
#include "core/analysis/structure_factor.hpp"
#include "core/lattice.hpp"
#include "core/random.hpp"

namespace molten::analysis {
namespace {

constexpr double kTau = 2.0 * std::numbers::pi;

struct Lattice {
  ParticleStore store;
  Box box;
};

Lattice lattice(LatticeKind kind, std::array<int, 3> cells, Vec3 origin = Vec3::Zero()) {
  LatticeSpec spec;
  spec.kind = kind;
  spec.cells = cells;
  spec.origin = origin;
  Lattice l;
  add_lattice(l.store, spec);
  l.box = lattice_box(spec);
  return l;
}

// Largest node error of the solver against 1 + a exp(-D |q|^2 t) cos(q.x + phase).
double mode_error(const Grid& grid, std::array<int, 3> m) {
  const double diffusivity = 0.1, t = 0.9, a = 0.3, phase = 0.4;
  auto mode = [&](const Vec3& s) { return kTau * (m[0] * s[0] + m[1] * s[1] + m[2] * s[2]) + phase; };
  SpectralHeat heat(grid, diffusivity);
  heat.set([&](const Vec3& s) { return 1.0 + a * std::cos(mode(s)); });
  heat.advance(0.4);
  heat.advance(t - 0.4);  // steps compose: exp is exact
  double q2 = 0.0;
  for (int k = 0; k < grid.dimension; ++k) q2 += std::pow(kTau * m[k] / grid.lengths[k], 2);
  const double amplitude = a * std::exp(-diffusivity * q2 * t);
  EXPECT_GT(amplitude, 0.1 * a);  // a real decay, neither vanished ...
  EXPECT_LT(amplitude, 0.9 * a);  // ... nor negligible
  double worst = 0.0;
  for (int i = 0; i < grid.n[0]; ++i) {
    for (int j = 0; j < grid.n[1]; ++j) {
      for (int k = 0; k < grid.n[2]; ++k) {
        const Vec3 s(double(i) / grid.n[0], double(j) / grid.n[1], double(k) / grid.n[2]);
        worst = std::max(worst, std::abs(heat.field()[grid.index(i, j, k)] - 1.0 - amplitude * std::cos(mode(s))));
      }
    }
  }
  return worst;
}

TEST(SpectralHeat, FourierModeDecaysAsExponential) {
  const Box box = Box::periodic(Vec3(-1.0, 0.5, 2.0), Vec3(4.0, 6.5, 9.0));
  EXPECT_LT(mode_error(Grid::over(box, {16, 12, 10}, 3), {1, -2, 1}), 1e-12);
  EXPECT_LT(mode_error(Grid::over(box, {15, 12, 10}, 3), {0, 1, 3}), 1e-12);  // odd n, halved-axis mode
  EXPECT_LT(mode_error(Grid::over(box, {16, 9, 1}, 2), {2, -1, 0}), 1e-12);
}

// Largest error at the particles after depositing a smooth field on an n^3 grid
// and interpolating it back: both steps smooth over about one node spacing.
double round_trip_error(const Lattice& l, int n) {
  const Vec3 L = l.box.lengths();
  auto field = [&](const Vec3& x) {
    const Vec3 s = (x - l.box.lo()).cwiseQuotient(L);
    return std::sin(kTau * s[0]) * std::cos(kTau * s[1]) + 0.5 * std::cos(kTau * s[2]);
  };
  std::vector<double> values(l.store.size());
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = field(l.store.position(i));
  const Grid grid = Grid::over(l.box, {n, n, n}, 3);
  const std::vector<double> back = interpolate_to_particles(grid, sample_to_grid(grid, l.store, values), l.store);
  double error = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) error = std::max(error, std::abs(back[i] - values[i]));
  return error;
}

TEST(GridTransfer, SampleAndInterpolateRoundTrip) {
  // Grids coarser than the FCC sites (24 cells, 48 sites a side), so every node
  // receives a deposit, and not aligned with them.
  const Lattice l = lattice(LatticeKind::fcc, {24, 24, 24}, Vec3(0.3, -0.2, 0.1));
  const double coarse = round_trip_error(l, 10), fine = round_trip_error(l, 20);
  EXPECT_LT(fine, 0.06);           // of a field spanning [-1.5, 1.5], at 20 nodes per wavelength
  EXPECT_GT(coarse / fine, 3.0);   // second order in the node spacing (measured 3.8)

  // A grid finer than the particles leaves nodes empty: refused, not filled with zeros.
  std::vector<double> values(l.store.size(), 1.0);
  EXPECT_THROW(sample_to_grid(Grid::over(l.box, {60, 60, 60}, 3), l.store, values), std::invalid_argument);
}

TEST(StructureFactor, PerfectFccAtReciprocalLatticeVectors) {
  const Lattice l = lattice(LatticeKind::fcc, {3, 3, 3}, Vec3(0.4, -1.3, 2.2));
  const double n = static_cast<double>(l.store.size());
  const double g = kTau / std::sqrt(2.0);  // 2 pi / a
  // FCC's reciprocal lattice: h, k, l all even or all odd; every site in phase, S = N.
  for (const Vec3& hkl : {Vec3(1, 1, 1), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(3, 1, -1), Vec3(0, 0, -4)}) {
    EXPECT_NEAR(structure_factor(l.store, g * hkl), n, 1e-9 * n) << hkl.transpose();
  }
  // Mixed parity (the basis cancels) and a box mode between the peaks: S = 0.
  for (const Vec3& hkl : {Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(1.0 / 3.0, 0, 0), Vec3(1, 1, 1.0 / 3.0)}) {
    EXPECT_NEAR(structure_factor(l.store, g * hkl), 0.0, 1e-9 * n) << hkl.transpose();
  }
  EXPECT_NEAR(crystallinity(l.store, LatticeKind::fcc, 1.0), 1.0, 1e-12);
}

TEST(StructureFactor, GridAgreesWithDirectSum) {
  // A small random system in a periodic box: S(q) fluctuates around 1 at every q.
  const Box box = Box::periodic(Vec3::Zero(), Vec3(5.0, 6.0, 4.0));
  ParticleStore store;
  Random rng(11);
  for (int i = 0; i < 150; ++i) {
    ParticleInit p;
    p.position = {rng.uniform(0.0, 5.0), rng.uniform(0.0, 6.0), rng.uniform(0.0, 4.0)};
    store.add(p);
  }
  const Grid grid = Grid::over(box, {64, 64, 64}, 3);
  const GridStructureFactor on_grid(store, grid);
  // Up to |m| = 4 of n = 64 the aliases left after the window correction are
  // below 5 % of S (measured: at most 2.5 %).
  double worst = 0.0;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      for (int k = -4; k <= 4; ++k) {
        const Vec3 q = kTau * Vec3(i, j, k).cwiseQuotient(box.lengths());
        const double direct = structure_factor(store, q);
        worst = std::max(worst, std::abs(on_grid.at({i, j, k}) - direct) / std::max(direct, 1.0));
      }
    }
  }
  EXPECT_LT(worst, 0.05);

  // In 2-D: a sheet's first peaks, (0, 2) and (1, 1) in the rectangular cell, at
  // m = (0, 2 c_y) and (c_x, c_y). The other peaks alias onto them coherently,
  // which the window correction cannot undo: within 2 % (measured 1.1 %).
  const Lattice sheet = lattice(LatticeKind::hex_sheet, {6, 4, 1});
  const GridStructureFactor sheet_grid(sheet.store, Grid::over(sheet.box, {50, 50, 1}, 2));
  const double n = static_cast<double>(sheet.store.size());
  EXPECT_NEAR(sheet_grid.at({0, 8, 0}), n, 0.02 * n);
  EXPECT_NEAR(sheet_grid.at({6, 4, 0}), n, 0.02 * n);
  EXPECT_NEAR(sheet_grid.at({1, 0, 0}), 0.0, 1e-9 * n);
}

TEST(StructureFactor, CrystallinityFallsFromLatticeToRandom) {
  for (LatticeKind kind : {LatticeKind::fcc, LatticeKind::hcp, LatticeKind::hex_sheet}) {
    Lattice l = lattice(kind, {4, 3, 4}, Vec3(-2.0, 3.5, 0.25));
    EXPECT_NEAR(crystallinity(l.store, kind, 1.0), 1.0, 1e-12) << static_cast<int>(kind);
    // Random positions in the lattice's box: about 1 / N.
    Random rng(5);
    const Vec3 lo = l.box.lo(), hi = l.box.hi();
    for (std::size_t i = 0; i < l.store.size(); ++i) {
      l.store.x[i] = rng.uniform(lo[0], hi[0]);
      l.store.y[i] = rng.uniform(lo[1], hi[1]);
      if (kind != LatticeKind::hex_sheet) l.store.z[i] = rng.uniform(lo[2], hi[2]);
    }
    EXPECT_LT(crystallinity(l.store, kind, 1.0), 0.1) << static_cast<int>(kind);
  }
}

TEST(BondFraction, OneAtStartFallsWhenScrambled) {
  const Lattice l = lattice(LatticeKind::fcc, {4, 4, 4});
  const double radius = 1.2;  // the first shell (r_o) only
  const std::vector<Bond> bonds = bonds_within(l.store, l.box, radius);
  EXPECT_EQ(bonds.size(), l.store.size() * 6);  // 12 neighbours each, each bond once
  for (double f : bond_fraction(bonds, l.store, l.box, radius)) ASSERT_EQ(f, 1.0);

  // Reordering keeps ids, so nothing is lost; a uniform shift across the periodic box neither.
  ParticleStore moved = l.store;
  std::vector<std::uint32_t> order(moved.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(order.size() - 1 - i);
  moved.permute(order);
  for (std::size_t i = 0; i < moved.size(); ++i) moved.x[i] = l.box.wrap(moved.x[i] + 2.9, 0);
  for (double f : bond_fraction(l.store, moved, l.box, radius)) ASSERT_EQ(f, 1.0);

  // Scramble every other particle: the rest keep their bonds among themselves.
  Random rng(9);
  for (std::size_t i = 0; i < moved.size(); i += 2) {
    moved.x[i] = rng.uniform(0.0, l.box.hi()[0]);
    moved.y[i] = rng.uniform(0.0, l.box.hi()[1]);
    moved.z[i] = rng.uniform(0.0, l.box.hi()[2]);
  }
  const std::vector<double> f = bond_fraction(bonds, moved, l.box, radius);
  double scrambled = 0.0, kept = 0.0;
  for (std::size_t i = 0; i < moved.size(); ++i) (i % 2 == 0 ? scrambled : kept) += f[i];
  scrambled /= static_cast<double>(moved.size() / 2);
  kept /= static_cast<double>(moved.size() / 2);
  EXPECT_LT(scrambled, 0.1);  // measured 0.04: a bond survives only by chance
  EXPECT_GT(kept, 0.25);      // measured 0.36: the bonds within the unscrambled half
  EXPECT_LT(kept, 0.75);
}

// The particle model against the spectral continuum at one resolution (the
// convergence study is docs/continuum-checks.md), with sigma, k and m not 1.
ContinuumError continuum_case(int dimension, HeatScaling scaling) {
  ContinuumCase c;
  c.dimension = dimension;
  c.cells = dimension == 3 ? std::array<int, 3>{8, 8, 8} : std::array<int, 3>{14, 8, 1};
  c.scaling = scaling;
  c.material.conductivity = 2.0;
  c.material.specific_heat = 1.5;
  c.mass = 1.25;
  const double lx = dimension == 3 ? 8.0 * std::sqrt(2.0) : 14.0;
  c.time = 0.6 * lx * lx / (kTau * kTau);  // D q^2 t = 0.64 for the fundamental, D = k / (sigma m)
  return compare_with_continuum(c);
}

TEST(Continuum, DimensionScalingMatchesSpectralSolution) {
  // theta = 1 + modes of total amplitude 0.2 (2-D), 0.28 (3-D), at r_o / L_x = 1/14
  // and 1/11.3. Measured rms 3.6e-4 and 8.2e-4, max 7.1e-4 and 2.1e-3.
  const ContinuumError sheet = continuum_case(2, HeatScaling::dimension);
  const ContinuumError block = continuum_case(3, HeatScaling::dimension);
  EXPECT_LT(sheet.nominal.rms, 1e-3);
  EXPECT_LT(sheet.nominal.max, 2e-3);
  EXPECT_LT(block.nominal.rms, 2e-3);
  EXPECT_LT(block.nominal.max, 5e-3);
}

TEST(Continuum, SeedScalingIsTwoThirdsOfTheDiffusivityIn3D) {
  // Measured rms 1.0e-3 against D x 2/3, 1.3e-2 against D.
  const ContinuumError seed = continuum_case(3, HeatScaling::seed);
  EXPECT_NEAR(seed.bulk.diffusivity, 2.0 / 3.0 * seed.nominal.diffusivity, 1e-15);
  EXPECT_LT(seed.bulk.rms, 2e-3);                     // the continuum with D x 2/3 ...
  EXPECT_GT(seed.nominal.rms, 5.0 * seed.bulk.rms);   // ... not the D of eq. 6.4
}

}  // namespace
}  // namespace molten::analysis
