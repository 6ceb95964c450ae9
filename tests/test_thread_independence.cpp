// Results are bitwise identical for any OpenMP thread count: every particle's
// sums are made by one thread in one order, and reductions use fixed blocks.

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/block_claims.hpp"
#include "core/simulation.hpp"
#include "core/streaming_pass.hpp"
#include "systems.hpp"

namespace molten {
namespace {

bool same_bits(const AlignedBuffer<double>& a, const AlignedBuffer<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

struct Outcome {
  ParticleStore store;
  Energies energies;
};

// A hot periodic FCC block of 4 cells^3 particles, `steps` steps.
// `unequal_masses`: the kernels that gather theta (features.hpp, Capacity)
// instead of those that take psi.
Outcome run_with_threads(int threads, const PairModel& model, int cells, int steps, bool unequal_masses) {
  omp_set_num_threads(threads);
  testing::System s = testing::fcc_system(cells, true, 1.5, 0.05, 21, 0.3);
  if (unequal_masses) {
    for (std::size_t i = 0; i < s.store.size(); ++i) s.store.mass[i] = 1.0 + 0.25 * static_cast<double>(i % 4);
  }
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  integrator.heat_substeps = 2;
  Simulation sim(s.store, s.box, model, integrator, {0.2, 3});
  sim.run(steps);
  Outcome out{sim.store(), sim.energies()};
  omp_set_num_threads(omp_get_num_procs());
  return out;
}

void expect_thread_count_independent(const PairModel& model, int cells = 8, int steps = 60,
                                     bool unequal_masses = false) {
  const Outcome one = run_with_threads(1, model, cells, steps, unequal_masses);
  for (int threads : {2, 3, 4}) {
    SCOPED_TRACE(threads);
    const Outcome other = run_with_threads(threads, model, cells, steps, unequal_masses);
    EXPECT_TRUE(std::memcmp(one.store.id.data(), other.store.id.data(), one.store.size() * sizeof(ParticleId)) == 0);
    EXPECT_TRUE(same_bits(one.store.x, other.store.x));
    EXPECT_TRUE(same_bits(one.store.y, other.store.y));
    EXPECT_TRUE(same_bits(one.store.z, other.store.z));
    EXPECT_TRUE(same_bits(one.store.vx, other.store.vx));
    EXPECT_TRUE(same_bits(one.store.vy, other.store.vy));
    EXPECT_TRUE(same_bits(one.store.vz, other.store.vz));
    EXPECT_TRUE(same_bits(one.store.fx, other.store.fx));
    EXPECT_TRUE(same_bits(one.store.psi, other.store.psi));
    EXPECT_TRUE(same_bits(one.store.heat_rate, other.store.heat_rate));
    EXPECT_EQ(std::memcmp(&one.energies, &other.energies, sizeof(Energies)), 0);
  }
}

TEST(ThreadIndependence, SeedScalingBitwise) { expect_thread_count_independent(PairModel{}); }

TEST(ThreadIndependence, UnequalMassesBitwise) { expect_thread_count_independent(PairModel{}, 8, 60, true); }

TEST(ThreadIndependence, SymmetricScalingBitwise) {
  PairModel model;
  model.heat_scaling = HeatScaling::symmetric;
  expect_thread_count_independent(model);
}

// The 2,048 particles above run the streaming passes on one thread
// (core/streaming_pass.hpp); 2,916 and 16,384 run them on the team too.
TEST(ThreadIndependence, StreamingPassesInParallelBitwise) {
  ASSERT_FALSE(streams_in_parallel(4 * 8 * 8 * 8));
  ASSERT_TRUE(streams_in_parallel(4 * 9 * 9 * 9));
  ASSERT_TRUE(streams_in_parallel(4 * 16 * 16 * 16));
  expect_thread_count_independent(PairModel{}, 9, 12);
  expect_thread_count_independent(PairModel{}, 16, 12);
}

// The pair kernels' rows (core/block_claims.hpp): a team of `team` threads
// takes blocks of `rows_per_block` from ranges made for `owners` threads;
// every block must be taken exactly once, whoever takes it. With
// `first_waits`, thread 0 takes nothing until the others are done, so they
// take its whole range from the back.
std::vector<int> times_taken(std::size_t rows, std::size_t rows_per_block, int owners, int team, bool first_waits) {
  OwnedBlocks claims(rows, rows_per_block, owners);
  std::vector<std::atomic<int>> taken(claims.blocks());
#pragma omp parallel num_threads(team)
  {
    const int thread = omp_get_thread_num();
    auto take_all = [&] {
      for (std::size_t b; (b = claims.take(thread)) < claims.blocks();) taken[b].fetch_add(1);
    };
    if (first_waits) {
      if (thread != 0) take_all();
#pragma omp barrier
      if (thread == 0) take_all();
    } else {
      take_all();
    }
  }
  return {taken.begin(), taken.end()};
}

TEST(ThreadIndependence, OwnedBlocksTakeEveryBlockOnce) {
  struct Case {
    std::size_t rows, rows_per_block;
    int owners, team;
  };
  for (const Case c : {Case{0, 64, 2, 2}, {1, 64, 2, 2}, {32000, 1024, 2, 2}, {256000, 1024, 2, 2}, {1000, 64, 3, 3},
                       {5000, 64, 4, 4}, {100, 64, 8, 4}, {32000, 1024, 2, 4}, {32000, 1024, 4, 2}, {4097, 1024, 1, 3}}) {
    for (bool first_waits : {false, true}) {
      SCOPED_TRACE(::testing::Message() << c.rows << " rows, " << c.rows_per_block << " per block, " << c.owners
                                      << " owners, a team of " << c.team << (first_waits ? ", thread 0 late" : ""));
      const std::vector<int> taken = times_taken(c.rows, c.rows_per_block, c.owners, c.team, first_waits);
      const std::size_t blocks = (c.rows + c.rows_per_block - 1) / c.rows_per_block;
      ASSERT_EQ(taken.size(), blocks);
      for (std::size_t b = 0; b < blocks; ++b) EXPECT_EQ(taken[b], 1) << "block " << b;
    }
  }
}

// Each thread owns the blocks over the rows the streaming passes'
// schedule(static) gives it, as this OpenMP runtime splits them, to within
// half a block at each end; on its own, a thread takes them in order first.
TEST(ThreadIndependence, OwnedBlocksFollowTheStaticSchedule) {
  for (int threads : {1, 2, 3, 4, 7}) {
    for (const std::size_t rows : {std::size_t{32000}, std::size_t{256000}, std::size_t{1000003}}) {
      const std::size_t rows_per_block = 1024;
      SCOPED_TRACE(::testing::Message() << threads << " threads, " << rows << " rows");
      std::vector<int> owner(rows, -1), owner_simd(rows, -1);
      int team = 0;
#pragma omp parallel num_threads(threads)
      {
#pragma omp single
        team = omp_get_num_threads();
        const int me = omp_get_thread_num();
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < rows; ++i) owner[i] = me;
        // The kernel's pack of its records is a `for simd`: the same split.
#pragma omp for simd schedule(static)
        for (std::size_t i = 0; i < rows; ++i) owner_simd[i] = me;
      }
      if (team != threads) GTEST_SKIP() << "the runtime gave " << team << " of " << threads << " threads";
      EXPECT_TRUE(owner == owner_simd) << "for simd schedule(static) splits the rows differently";
      std::vector<std::size_t> share_begin(static_cast<std::size_t>(threads) + 1, rows);
      for (std::size_t i = rows; i-- > 0;) share_begin[static_cast<std::size_t>(owner[i])] = i;

      const OwnedBlocks layout(rows, rows_per_block, threads);
      EXPECT_EQ(layout.first_block(0), 0u);
      EXPECT_EQ(layout.first_block(threads), layout.blocks());
      for (int t = 1; t < threads; ++t) {
        const double off = static_cast<double>(layout.first_block(t) * rows_per_block) -
                           static_cast<double>(share_begin[static_cast<std::size_t>(t)]);
        EXPECT_LE(std::abs(off), rows_per_block / 2.0) << "thread " << t;
      }
      // Alone, a thread takes its own blocks in order, then the next thread's from the back.
      for (int t = 0; t < threads; ++t) {
        OwnedBlocks alone(rows, rows_per_block, threads);
        for (std::size_t b = layout.first_block(t); b < layout.first_block(t + 1); ++b) {
          EXPECT_EQ(alone.take(t), b) << "thread " << t;
        }
        if (threads > 1) {
          const int next = (t + 1) % threads;
          EXPECT_EQ(alone.take(t), layout.first_block(next + 1) - 1) << "thread " << t << " stealing";
        }
      }
    }
  }
}

}  // namespace
}  // namespace molten
