// The particle store's layout and the lattice builders' geometry, including
// N_i membership on shells that sit exactly at r_b and zero net force on
// perfect lattices.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>

#include "core/lattice.hpp"
#include "core/neighbour_list.hpp"
#include "kernels/dispatch.hpp"

namespace molten {
namespace {

TEST(AlignedBuffer, AlignedPaddedAndZeroPastSize) {
  AlignedBuffer<double> b(13);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % kColumnAlignment, 0u);
  EXPECT_EQ(b.capacity() % kPadElements<double>, 0u);
  EXPECT_GE(b.capacity(), 13u);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = 1.0 + static_cast<double>(i);
  b.resize(5);
  for (std::size_t i = 5; i < b.capacity(); ++i) EXPECT_EQ(b.data()[i], 0.0);
  b.resize(1000);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % kColumnAlignment, 0u);
  EXPECT_EQ(b[4], 5.0);
  EXPECT_EQ(b[5], 0.0);
}

TEST(AlignedBuffer, AlignUpAndDownRoundToTheMultiple) {
  for (const std::size_t align : {std::size_t{64}, kHugePage}) {
    for (const std::uintptr_t v : {std::uintptr_t{0}, std::uintptr_t{1}, std::uintptr_t{align - 1}, std::uintptr_t{align},
                                   std::uintptr_t{align + 1}, std::uintptr_t{7 * align + 3}}) {
      const std::uintptr_t up = align_up(v, align), down = align_down(v, align);
      EXPECT_EQ(up % align, 0u) << v;
      EXPECT_EQ(down % align, 0u) << v;
      EXPECT_LE(down, v);
      EXPECT_GE(up, v);
      EXPECT_LT(up - down, v % align == 0 ? 1 : 2 * align) << v;
      EXPECT_EQ(up == down, v % align == 0) << v;
    }
  }
  EXPECT_EQ(align_down(kHugePage + 5, kHugePage), kHugePage);
  EXPECT_EQ(align_up(kHugePage + 5, kHugePage), 2 * kHugePage);
}

TEST(ParticleStore, OptionalColumnsOnlyWhenAsked) {
  ParticleStore plain;
  plain.resize(10);
  EXPECT_EQ(plain.specific_heat.size(), 0u);
  EXPECT_EQ(plain.conductivity.size(), 0u);
  ParticleStore rich(OptionalColumns{true, true});
  rich.resize(10);
  EXPECT_EQ(rich.specific_heat.size(), 10u);
  EXPECT_EQ(rich.conductivity.size(), 10u);
  EXPECT_GT(rich.bytes(), plain.bytes());
}

TEST(ParticleStore, PermuteKeepsIdsWithTheirParticles) {
  ParticleStore s(OptionalColumns{true, false});
  for (int i = 0; i < 20; ++i) {
    s.add({Vec3(i, 2 * i, 3 * i), Vec3(-i, 0, 0), 1.0 + i, 0.5 * i, i % 3});
    s.specific_heat[static_cast<std::size_t>(i)] = 10.0 + i;
  }
  std::vector<std::uint32_t> order(20);
  std::iota(order.begin(), order.end(), 0u);
  std::reverse(order.begin(), order.end());
  s.permute(order);
  for (std::size_t k = 0; k < 20; ++k) {
    const double i = static_cast<double>(s.id[k]);
    EXPECT_EQ(s.id[k], static_cast<ParticleId>(19 - k));
    EXPECT_EQ(s.x[k], i);
    EXPECT_EQ(s.z[k], 3 * i);
    EXPECT_EQ(s.vx[k], -i);
    EXPECT_EQ(s.mass[k], 1.0 + i);
    EXPECT_EQ(s.psi[k], 0.5 * i);
    EXPECT_EQ(s.specific_heat[k], 10.0 + i);
    EXPECT_EQ(s.material[k], static_cast<std::int32_t>(s.id[k] % 3));
  }
  EXPECT_EQ(s.find(7), std::optional<std::size_t>(12));
  EXPECT_THROW(s.permute(std::vector<std::uint32_t>(3)), std::invalid_argument);
}

struct Shells {
  int nearest = 0;       // at r_o
  double closest = 1e9;  // smallest distance
};

Shells shells(const ParticleStore& s, const Box& box, std::size_t i) {
  Shells out;
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (j == i) continue;
    const double r = box.minimum_image(s.position(j) - s.position(i)).norm();
    out.closest = std::min(out.closest, r);
    if (std::abs(r - 1.0) < 1e-9) ++out.nearest;
  }
  return out;
}

TEST(Lattice, NearestNeighboursAtSpacing) {
  struct Case {
    LatticeKind kind;
    std::array<int, 3> cells;
    std::size_t count;
    int nearest;
  };
  for (const Case& c : {Case{LatticeKind::fcc, {3, 3, 3}, 108, 12}, Case{LatticeKind::hcp, {4, 3, 3}, 144, 12},
                        Case{LatticeKind::hex_sheet, {5, 3, 1}, 30, 6}}) {
    LatticeSpec spec;
    spec.kind = c.kind;
    spec.cells = c.cells;
    ParticleStore s;
    EXPECT_EQ(add_lattice(s, spec), c.count);
    const Box box = lattice_box(spec);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Shells sh = shells(s, box, i);
      EXPECT_NEAR(sh.closest, 1.0, 1e-12);
      EXPECT_EQ(sh.nearest, c.nearest) << "particle " << i;
    }
  }
}

TEST(Lattice, JitterIsSeededAndBounded) {
  LatticeSpec spec;
  spec.jitter = 0.1;
  spec.seed = 42;
  ParticleStore a, b, perfect;
  add_lattice(a, spec);
  add_lattice(b, spec);
  spec.jitter = 0.0;
  add_lattice(perfect, spec);
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]);
    largest = std::max(largest, (a.position(i) - perfect.position(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(largest, 0.1);
  EXPECT_GT(largest, 0.05);
}

// n_i and forces on a perfect lattice through the parallel kernel.
struct Evaluated {
  ParticleStore store;
  Box box;
};

Evaluated evaluate_lattice(const LatticeSpec& spec, bool periodic) {
  Evaluated e;
  add_lattice(e.store, spec);
  e.box = lattice_box(spec);
  if (!periodic) e.box = Box::open(e.box.lo(), e.box.hi());
  PairModel model;
  NeighbourList list(model.cutoff(), {0.2, 0});
  list.build(e.store, e.box);
  const ParallelPairKernel kernel(model);
  kernel(select_features(model, {true, false, false}, true), e.box, list, e.store);
  return e;
}

TEST(Membership, ShellsExactlyAtCutoffAreOutsideDespiteRoundOff) {
  // FCC: 12 at r_o and 6 at sqrt(2) r_o are in; the 24 at sqrt(3) r_o = r_b are out.
  // HCP: 12 + 6 + 2 (at sqrt(8/3) r_o); its 18 at sqrt(3) r_o are out.
  // Hexagonal sheet: 6 at r_o; the 6 at sqrt(3) r_o = r_b are out.
  struct Case {
    LatticeKind kind;
    std::array<int, 3> cells;
    double expected;
  };
  for (const Case& c : {Case{LatticeKind::fcc, {4, 4, 4}, 18.0}, Case{LatticeKind::hcp, {5, 3, 3}, 20.0},
                        Case{LatticeKind::hex_sheet, {6, 3, 1}, 6.0}}) {
    for (double offset : {0.0, 1000.37, -123456.789}) {
      LatticeSpec spec;
      spec.kind = c.kind;
      spec.cells = c.cells;
      spec.origin = Vec3(offset, -0.5 * offset, 0.25 * offset);
      const Evaluated e = evaluate_lattice(spec, true);
      for (std::size_t i = 0; i < e.store.size(); ++i) {
        ASSERT_EQ(e.store.n_neighbours[i], c.expected) << "offset " << offset << ", particle " << i;
      }
    }
  }
}

TEST(PerfectLattice, ZeroNetForceOnEveryParticleWhenPeriodic) {
  for (LatticeKind kind : {LatticeKind::fcc, LatticeKind::hcp, LatticeKind::hex_sheet}) {
    LatticeSpec spec;
    spec.kind = kind;
    spec.cells = {5, 3, 3};
    const Evaluated e = evaluate_lattice(spec, true);
    for (std::size_t i = 0; i < e.store.size(); ++i) {
      ASSERT_LT(e.store.force(i).norm(), 1e-12) << "particle " << i;
    }
  }
}

TEST(PerfectLattice, ZeroNetForceOnInteriorParticlesWhenOpen) {
  LatticeSpec spec;
  spec.cells = {6, 6, 6};
  const Evaluated e = evaluate_lattice(spec, false);
  const double margin = std::sqrt(3.0) + 1e-6;
  int interior = 0;
  double surface_force = 0.0;
  for (std::size_t i = 0; i < e.store.size(); ++i) {
    const Vec3 p = e.store.position(i);
    const bool inside = ((p - e.box.lo()).array() > margin).all() && ((e.box.hi() - p).array() > margin + 0.7).all();
    if (inside) {
      ++interior;
      ASSERT_LT(e.store.force(i).norm(), 1e-12) << "particle " << i;
    } else {
      surface_force = std::max(surface_force, e.store.force(i).norm());
    }
  }
  EXPECT_GT(interior, 50);
  EXPECT_GT(surface_force, 0.1) << "surface particles are pulled inwards";
}

}  // namespace
}  // namespace molten
