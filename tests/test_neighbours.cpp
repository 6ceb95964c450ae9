// Cell grid and Verlet lists against the brute-force O(N^2) search of the
// reference path, on configurations chosen to break a cell list.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/neighbour_list.hpp"
#include "kernels/reference/brute_force_neighbours.hpp"
#include "systems.hpp"

namespace molten {
namespace {

using testing::System;

// Every list equals the brute-force set (as sets: order is the cell scan's).
void expect_matches_brute_force(ParticleStore& store, const Box& box, double cutoff, double skin) {
  NeighbourList list(cutoff, {skin, 1});
  list.build(store, box);
  const reference::NeighbourSets expected = reference::brute_force_neighbours(store, box, list.range() * list.range());
  ASSERT_EQ(list.size(), store.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    std::vector<std::uint32_t> got(list.row(i), list.row(i) + list.count(i));
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, expected[i]) << "particle " << i;
    total += got.size();
  }
  EXPECT_EQ(list.pair_entries(), total);
}

TEST(NeighbourList, RandomGasMatchesBruteForce) {
  System s = testing::random_cloud(1500, 12.0);
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

TEST(NeighbourList, ClusteredMatchesBruteForce) {
  // Dense clumps far apart: most cells empty, a few crowded.
  System s;
  Random rng(5);
  for (int c = 0; c < 6; ++c) {
    const Vec3 centre(rng.uniform(0, 40), rng.uniform(0, 40), rng.uniform(0, 40));
    for (int k = 0; k < 200; ++k) {
      s.store.add({centre + Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)), Vec3::Zero(), 1, 0, 0});
    }
  }
  s.box = Box::open(Vec3::Zero(), Vec3::Constant(40));
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

TEST(NeighbourList, AllInOneCellMatchesBruteForce) {
  System s = testing::random_cloud(400, 1.5);
  NeighbourList probe(std::sqrt(3.0), {0.2, 0});
  probe.build(s.store, s.box);
  EXPECT_EQ(probe.grid().cell_count(), 1u);
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

TEST(NeighbourList, PeriodicWrapMatchesBruteForce) {
  System s = testing::fcc_system(5, true, 1.0, 0.3);
  // Push particles across every face so the build must wrap them.
  for (std::size_t i = 0; i < s.store.size(); i += 7) s.store.x[i] += s.box.lengths()[0] * (i % 2 ? 1.0 : -1.0);
  for (std::size_t i = 0; i < s.store.size(); i += 5) s.store.z[i] -= 0.5;
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    EXPECT_GE(s.store.x[i], s.box.lo()[0]);
    EXPECT_LT(s.store.x[i], s.box.hi()[0]);
  }
}

TEST(NeighbourList, SmallPeriodicBoxWithFewCellsMatchesBruteForce) {
  // 2 cells along each axis: the wrapped stencil visits each cell once.
  System s = testing::fcc_system(3, true, 1.0, 0.1);
  NeighbourList probe(std::sqrt(3.0), {0.2, 0});
  probe.build(s.store, s.box);
  EXPECT_EQ(probe.grid().dims()[0], 2);
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

TEST(NeighbourList, PeriodicBoxTooSmallIsRefused) {
  System s = testing::fcc_system(2, true);  // L = 2.83 < 2 (sqrt(3) + 0.2)
  NeighbourList list(std::sqrt(3.0), {0.2, 0});
  EXPECT_THROW(list.build(s.store, s.box), std::invalid_argument);
}

TEST(NeighbourList, ParticlesFarOutsideKeepMemoryLinear) {
  System s = testing::random_cloud(1000, 10.0);
  s.store.x[3] = 1e9;
  s.store.y[4] = -1e12;
  s.store.z[5] = 3e7;
  NeighbourList list(std::sqrt(3.0), {0.2, 1});
  list.build(s.store, s.box);
  EXPECT_LE(list.grid().cell_count(), CellGrid::max_cells_per_particle * s.store.size() + 8);
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

TEST(NeighbourList, NonFinitePositionIsAClearError) {
  System s = testing::random_cloud(50, 5.0);
  s.store.y[10] = std::nan("");
  NeighbourList list(std::sqrt(3.0), {0.2, 0});
  try {
    list.build(s.store, s.box);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("id 10"), std::string::npos) << e.what();
  }
}

TEST(NeighbourList, RebuildsOnlyAfterHalfSkinDisplacement) {
  System s = testing::fcc_system(4, true, 1.0, 0.0);
  NeighbourList list(std::sqrt(3.0), {0.2, 0});
  EXPECT_TRUE(list.needs_rebuild(s.store));
  list.build(s.store, s.box);
  EXPECT_FALSE(list.needs_rebuild(s.store));
  s.store.y[17] += 0.099;
  EXPECT_FALSE(list.needs_rebuild(s.store));
  s.store.y[17] += 0.002;
  EXPECT_TRUE(list.needs_rebuild(s.store));
  // A jump by a box length is a displacement: only a build wraps positions,
  // and the rows wraps() leaves unmarked take x_j - x_i without an image.
  list.build(s.store, s.box);
  s.store.x[3] += s.box.lengths()[0];
  EXPECT_TRUE(list.needs_rebuild(s.store));
}

TEST(NeighbourList, RowsAwayFromThePeriodicFacesNeedNoImage) {
  // wraps(i) marks the rows of particles within the list range of a periodic
  // face; every pair of any other row keeps a zero minimum-image shift while
  // each particle moves up to skin/2, so the kernels may skip the shift there.
  System s = testing::fcc_system(10, true, 1.0, 0.05);
  const double skin = 0.2;
  NeighbourList list(std::sqrt(3.0), {skin, 0});
  list.build(s.store, s.box);
  const double range = list.range();
  std::size_t marked = 0;
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    const Vec3 x = s.store.position(i);
    const bool near_face = ((x - s.box.lo()).array() < range).any() || ((s.box.hi() - x).array() < range).any();
    ASSERT_EQ(list.wraps(i), near_face) << "particle " << i;
    marked += list.wraps(i) ? 1 : 0;
    if (list.wraps(i)) continue;
    for (std::uint32_t k = 0; k < list.count(i); ++k) {
      const Vec3 d = s.store.position(list.neighbour(i, k)) - x;
      ASSERT_LT(d.cwiseAbs().maxCoeff(), range) << "pair " << i << ", " << list.neighbour(i, k);
    }
  }
  // 1 - (1 - 2 * 1.93 / L)^3 = 0.62 of the rows at L = 10 sqrt(2).
  EXPECT_GT(marked, s.store.size() / 2);
  EXPECT_LT(marked, 3 * s.store.size() / 4);

  // Every particle moves just under skin/2 in a random direction, no rebuild:
  // the unmarked rows' differences are their own minimum images, bitwise.
  Random rng(11);
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    const Vec3 dir = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    const Vec3 x = s.store.position(i) + 0.4999 * skin * dir;
    s.store.x[i] = x[0], s.store.y[i] = x[1], s.store.z[i] = x[2];
  }
  ASSERT_FALSE(list.needs_rebuild(s.store));
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    if (list.wraps(i)) continue;
    for (std::uint32_t k = 0; k < list.count(i); ++k) {
      const Vec3 d = s.store.position(list.neighbour(i, k)) - s.store.position(i);
      ASSERT_EQ(s.box.minimum_image(d), d) << "pair " << i << ", " << list.neighbour(i, k);
    }
  }

  // Built positions outside the box (a build resumed in another box) mark
  // every row; so does a box shorter than 2 (range + skin); an open box none.
  {
    NeighbourList resumed(std::sqrt(3.0), {skin, 0});
    std::vector<double> x0(s.store.x.begin(), s.store.x.end()), y0(s.store.y.begin(), s.store.y.end()),
        z0(s.store.z.begin(), s.store.z.end());
    x0[7] = s.box.hi()[0] + 0.5;
    resumed.restore(s.store, s.box, x0, y0, z0, 1);
    for (std::size_t i = 0; i < s.store.size(); ++i) ASSERT_TRUE(resumed.wraps(i));
  }
  System small = testing::fcc_system(3, true, 1.0, 0.05);
  ASSERT_LT(0.5 * small.box.lengths().minCoeff(), range + skin);
  list.build(small.store, small.box);
  for (std::size_t i = 0; i < small.store.size(); ++i) ASSERT_TRUE(list.wraps(i));
  System open = testing::fcc_system(10, false, 1.0, 0.05);
  list.build(open.store, open.box);
  for (std::size_t i = 0; i < open.store.size(); ++i) ASSERT_FALSE(list.wraps(i));
}

TEST(NeighbourList, ReorderingFollowsCellsAndKeepsIds) {
  System s = testing::fcc_system(5, true, 1.0, 0.05);
  // Shuffle the store so reordering has work to do.
  std::vector<std::uint32_t> shuffle(s.store.size());
  for (std::size_t i = 0; i < shuffle.size(); ++i) shuffle[i] = static_cast<std::uint32_t>((i * 7919) % shuffle.size());
  s.store.permute(shuffle);
  const ParticleStore before = s.store;
  NeighbourList list(std::sqrt(3.0), {0.2, 1});
  list.build(s.store, s.box);
  for (std::size_t i = 1; i < s.store.size(); ++i) {
    ASSERT_LE(list.grid().cell_of(i - 1), list.grid().cell_of(i)) << "store not in cell order at " << i;
  }
  for (std::size_t i = 0; i < s.store.size(); ++i) {
    const std::size_t k = *before.find(s.store.id[i]);
    EXPECT_LT(s.box.minimum_image(s.store.position(i) - before.position(k)).norm(), 1e-12);
    EXPECT_EQ(s.store.psi[i], before.psi[k]);
  }
  expect_matches_brute_force(s.store, s.box, std::sqrt(3.0), 0.2);
}

// Whether two lists hold the same rows, entry for entry; the first row that
// differs, when not.
::testing::AssertionResult same_rows(const NeighbourList& a, const NeighbourList& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " rows against " << b.size();
  if (a.pair_entries() != b.pair_entries()) {
    return ::testing::AssertionFailure() << a.pair_entries() << " entries against " << b.pair_entries();
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::equal(a.row(i), a.row(i) + a.count(i), b.row(i), b.row(i) + b.count(i))) {
      return ::testing::AssertionFailure() << "row " << i << " differs";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(NeighbourList, ListsAreBitwiseIndependentOfTheThreadCount) {
  // Clustered and periodic, so blocks of the build differ in cost and threads
  // take them in a different order on every run.
  System s = testing::fcc_system(7, true, 1.0, 0.3);
  for (std::size_t i = 0; i < s.store.size(); i += 3) s.store.x[i] *= 0.5;
  const int saved = omp_get_max_threads();
  std::vector<NeighbourList> lists;
  for (const int threads : {1, 2, 3, 4}) {
    omp_set_num_threads(threads);
    ParticleStore store = s.store;
    lists.emplace_back(std::sqrt(3.0), NeighbourSettings{0.2, 1});
    lists.back().build(store, s.box);
  }
  omp_set_num_threads(saved);
  for (std::size_t t = 1; t < lists.size(); ++t) EXPECT_TRUE(same_rows(lists[t], lists.front())) << t + 1 << " threads";
}

// The positions of `from`, a random_cloud of side 14, scaled by `scale` about its centre, into `to`.
void scale_cloud(const ParticleStore& from, double scale, ParticleStore& to) {
  for (std::size_t i = 0; i < from.size(); ++i) {
    to.x[i] = 7.0 + scale * (from.x[i] - 7.0);
    to.y[i] = 7.0 + scale * (from.y[i] - 7.0);
    to.z[i] = 7.0 + scale * (from.z[i] - 7.0);
  }
}

TEST(NeighbourList, RebuildKeepsMemoryWithinAFewPercentOfAFreshList) {
  // Grows by a third (the cloud contracts), then shrinks back: after either
  // rebuild the list holds at most 1/16 more index storage than a fresh one.
  System s = testing::random_cloud(3000, 14.0);
  NeighbourList list(std::sqrt(3.0), {0.2, 0});
  list.build(s.store, s.box);
  const ParticleStore sparse = s.store;
  for (const double scale : {0.9, 1.0}) {
    scale_cloud(sparse, scale, s.store);
    list.build(s.store, s.box);
    NeighbourList fresh(std::sqrt(3.0), {0.2, 0});
    fresh.build(s.store, s.box);
    ASSERT_EQ(list.pair_entries(), fresh.pair_entries());
    EXPECT_LE(list.bytes(), fresh.bytes() + fresh.pair_entries() * sizeof(std::uint32_t) / 16) << "scale " << scale;
  }
}

TEST(NeighbourList, AFirstBuildLeavesRoomForTheFirstRebuildToGrowALittle) {
  // A first build reserves 1/64 more index storage than it fills, so that a
  // rebuild listing a few more pairs (a settling block's first) keeps the
  // storage, and thread 0's rows are written in place, where a reallocation
  // wrote the whole list to fresh pages. A larger growth reallocates.
  const System s = testing::random_cloud(3000, 14.0);
  ParticleStore store = s.store;
  NeighbourList list(std::sqrt(3.0), {0.2, 0});
  list.build(store, s.box);
  const std::size_t first_bytes = list.bytes(), first_entries = list.pair_entries();
  const std::uint32_t* const storage = list.row(0);
  auto contract = [&](double scale) {
    scale_cloud(s.store, scale, store);
    list.build(store, s.box);
    NeighbourList fresh(std::sqrt(3.0), {0.2, 0});
    fresh.build(store, s.box);
    ASSERT_TRUE(same_rows(list, fresh)) << "scale " << scale;
  };
  contract(0.998);
  ASSERT_GT(list.pair_entries(), first_entries);
  ASSERT_LT(list.pair_entries(), first_entries + first_entries / 64) << "the case must grow by less than 1/64";
  EXPECT_EQ(list.bytes(), first_bytes) << "a growth by less than 1/64 keeps the first build's storage";
  EXPECT_EQ(list.row(0), storage) << "thread 0's rows written in place";
  contract(0.95);
  ASSERT_GT(list.pair_entries(), first_entries + first_entries / 64);
  EXPECT_GT(list.bytes(), first_bytes) << "a growth by more than 1/64 reallocates";
}

TEST(NeighbourList, RebuildsInTheLastListsStorageMatchAFreshList) {
  // Thread 0 writes its rows into the storage of the previous build. Rebuilds
  // that grow the list past that storage (the cloud contracts), reuse it (the
  // same positions again), shrink it by more than the list keeps (back to
  // the start), fill it exactly (the start again) and shrink it by less than
  // the list keeps (a slight expansion) must each give a fresh list's rows,
  // entry for entry, at any thread count. 400 particles are one block: on one
  // thread it outgrows the storage within that block.
  struct Case {
    std::size_t particles;
    double contracted;
  };
  struct RestoreThreads {  // however the test ends
    int saved = omp_get_max_threads();
    ~RestoreThreads() { omp_set_num_threads(saved); }
  } restore;
  for (const Case c : {Case{3000, 0.9}, Case{400, 0.5}}) {
    const System s = testing::random_cloud(c.particles, 14.0);
    for (const int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      ParticleStore store = s.store;
      NeighbourList list(std::sqrt(3.0), {0.2, 0});
      list.build(store, s.box);
      std::size_t last_bytes = list.bytes();
      enum class Storage { grows, kept, falls };
      struct Step {
        double scale;
        Storage storage;
      };
      for (const auto [scale, storage] : {Step{c.contracted, Storage::grows}, Step{c.contracted, Storage::kept},
                                          Step{1.0, Storage::falls}, Step{1.0, Storage::kept},
                                          Step{1.01, Storage::kept}}) {
        scale_cloud(s.store, scale, store);
        list.build(store, s.box);
        NeighbourList fresh(std::sqrt(3.0), {0.2, 0});
        fresh.build(store, s.box);
        const std::string where = std::to_string(c.particles) + " particles, " + std::to_string(threads) +
                                  " threads, scale " + std::to_string(scale);
        ASSERT_TRUE(same_rows(list, fresh)) << where;
        for (std::size_t i = 0; i < store.size(); ++i) {
          // The hand-vectorised kernel reads whole blocks past a row's end:
          // there the entries must be particles, and zeros past the last row.
          for (std::size_t k = 0; k < NeighbourList::kRowOverread; ++k) {
            const std::uint32_t past = list.row(i)[list.count(i) + k];
            ASSERT_LT(past, store.size()) << where << ", row " << i << ", " << k << " past its end";
            if (i + 1 == store.size()) {
              ASSERT_EQ(past, 0u) << where << ", " << k << " past the last row";
            }
          }
        }
        // The first contraction outgrows the storage, the second reuses it,
        // the way back shrinks it to the rows' size, and the same positions
        // again fill it exactly: there the scan's reservation for the last
        // rows exceeds the room left, and they go through the staging row.
        // The slight expansion lists about 3 % fewer pairs, and the old
        // rows' entries stay right past the new last row.
        if (storage == Storage::kept) {
          EXPECT_EQ(list.bytes(), last_bytes) << where;
        } else if (storage == Storage::falls) {
          EXPECT_LT(list.bytes(), last_bytes) << where;
        } else {
          EXPECT_GT(list.bytes(), last_bytes) << where;
        }
        last_bytes = list.bytes();
      }
    }
  }
}

}  // namespace
}  // namespace molten
