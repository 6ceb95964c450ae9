// Results are bitwise identical for any OpenMP thread count: every particle's
// sums are made by one thread in one order, and reductions use fixed blocks.

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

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
Outcome run_with_threads(int threads, const PairModel& model, int cells, int steps) {
  omp_set_num_threads(threads);
  const testing::System s = testing::fcc_system(cells, true, 1.5, 0.05, 21, 0.3);
  IntegratorSettings integrator;
  integrator.dt = 0.005;
  integrator.heat_substeps = 2;
  Simulation sim(s.store, s.box, model, integrator, {0.2, 3});
  sim.run(steps);
  Outcome out{sim.store(), sim.energies()};
  omp_set_num_threads(omp_get_num_procs());
  return out;
}

void expect_thread_count_independent(const PairModel& model, int cells = 8, int steps = 60) {
  const Outcome one = run_with_threads(1, model, cells, steps);
  for (int threads : {2, 3, 4}) {
    SCOPED_TRACE(threads);
    const Outcome other = run_with_threads(threads, model, cells, steps);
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

TEST(ThreadIndependence, SymmetricScalingBitwise) {
  PairModel model;
  model.heat_scaling = HeatScaling::symmetric;
  expect_thread_count_independent(model);
}

// The 2,048 particles above run the streaming passes on one thread
// (core/streaming_pass.hpp); 16,384 run them on the team too.
TEST(ThreadIndependence, StreamingPassesInParallelBitwise) {
  ASSERT_TRUE(streams_in_parallel(4 * 16 * 16 * 16));
  ASSERT_FALSE(streams_in_parallel(4 * 8 * 8 * 8));
  expect_thread_count_independent(PairModel{}, 16, 12);
}

}  // namespace
}  // namespace molten
