// Resource limits: the memory estimate against what a built scene really
// holds, the size parser behind --memory-limit, and the refusal message.

#include <gtest/gtest.h>
#include <omp.h>

#include <string>

#include "memory_estimate.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_reader.hpp"
#include "scenes_dir.hpp"
#include "small_scenes.hpp"

namespace molten {
namespace {

TEST(ParseMemorySize, AcceptsBinaryMultiplesAndBytes) {
  EXPECT_EQ(parse_memory_size("8G"), 8ULL << 30);
  EXPECT_EQ(parse_memory_size("500M"), 500ULL << 20);
  EXPECT_EQ(parse_memory_size("500MiB"), 500ULL << 20);
  EXPECT_EQ(parse_memory_size("64kb"), 64ULL << 10);
  EXPECT_EQ(parse_memory_size("1.5G"), 3ULL << 29);
  EXPECT_EQ(parse_memory_size("2T"), 2ULL << 40);
  EXPECT_EQ(parse_memory_size("4096"), 4096U);
  EXPECT_EQ(parse_memory_size("4096B"), 4096U);
}

TEST(ParseMemorySize, RefusesWhatIsNotASize) {
  for (const char* bad : {"", "G", "-1G", "0", "0.1", "8X", "8GG", "1e30T", "nan", "inf", "8 G"}) {
    EXPECT_THROW(parse_memory_size(bad), std::invalid_argument) << bad;
  }
}

TEST(FormatBytes, PicksTheUnit) {
  EXPECT_EQ(format_bytes(12), "12 bytes");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(3ULL << 30), "3 GiB");
}

// What the built simulation holds, as `molten info` reports it.
std::uint64_t measured(const scene::Scene& s) {
  const Simulation sim = scene::build_simulation(s);
  return sim.store().bytes() + sim.neighbours().bytes();
}

void expect_estimate_bounds(const scene::Scene& s) {
  // The store and lists the estimate names hold at least what was built, and
  // not so much more that a scene which fits would be refused: on one thread
  // and on two, where a rebuild's peak is higher (its growth with the threads:
  // ListsPeakGrowsWithTheThreads).
  const auto built = static_cast<double>(measured(s));
  const double count = static_cast<double>(scene::count_particles(s));
  for (const int threads : {1, 2}) {
    const MemoryEstimate e = estimate_memory(s, threads);
    // Exact for lattice blocks and sheets, the volume times the density for spheres.
    EXPECT_NEAR(static_cast<double>(e.particles), count, 0.06 * count) << s.name;
    const auto estimated = static_cast<double>(e.store + e.neighbours);
    EXPECT_GE(estimated, built) << s.name << ", " << threads << " threads";
    EXPECT_LE(estimated, 2.5 * built) << s.name << ", " << threads << " threads";
    EXPECT_GT(e.total(), e.store + e.neighbours) << s.name;
  }
}

TEST(MemoryEstimate, BoundsEveryReadyScene) {
  for (const auto& path : testing::ready_scenes()) expect_estimate_bounds(scene::read_scene_file(path.string()));
}

TEST(MemoryEstimate, BoundsASmallScene) {
  expect_estimate_bounds(scene::read_scene_text(testing::kEverySourceScene, "every_source"));
}

TEST(MemoryEstimate, CountsPairRecordsOnTheParallelPathOnly) {
  // ParticleStore::pair_records (32 bytes per particle) is filled by the
  // hand-vectorised kernel only: not on the reference path.
  const scene::Scene parallel = scene::read_scene_text("[[body]]\ncells = [8, 8, 8]\n", "parallel");
  scene::Scene reference = parallel;
  reference.path = Path::reference;
  expect_estimate_bounds(parallel);
  expect_estimate_bounds(reference);
  const MemoryEstimate p = estimate_memory(parallel, 2), r = estimate_memory(reference, 2);
  EXPECT_EQ(p.store - r.store, 32u * p.particles);
}

TEST(MemoryEstimate, CountsTheStoreAsTheKernelFillsIt) {
  // An 8 x 8 x 8 block (2,048 particles, whole cache lines) after one step on
  // the parallel path: the store the estimate counts is the store the kernel
  // left, its records one a particle, two with pair damping
  // (pair_record_doubles()).
  for (const bool damped : {false, true}) {
    const std::string text =
        std::string(damped ? "[forces]\npair_damping = 0.1\n" : "") + "[[body]]\ncells = [8, 8, 8]\n";
    const scene::Scene s = scene::read_scene_text(text, "block");
    Simulation sim = scene::build_simulation(s);
    sim.step();
    const std::size_t n = sim.store().size();
    ASSERT_EQ(n, 2048u);
    EXPECT_EQ(sim.store().pair_records.size(), pair_record_doubles(n, damped)) << "damped " << damped;
    EXPECT_EQ(estimate_memory(s, 2).store, sim.store().bytes()) << "damped " << damped;
  }
}

TEST(MemoryEstimate, GrowsWithTheCubeOfTheScale) {
  scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  const MemoryEstimate one = estimate_memory(s, 2);
  scene::scale_scene(s, 10);
  const MemoryEstimate ten = estimate_memory(s, 2);
  EXPECT_EQ(ten.particles, 1000 * one.particles);
  EXPECT_NEAR(static_cast<double>(ten.total()), 1000.0 * static_cast<double>(one.total()),
              1e-6 * static_cast<double>(ten.total()));
}

TEST(MemoryEstimate, ListsPeakGrowsWithTheThreads) {
  // A rebuild that reallocates the storage holds the old and the new storage
  // and the other threads' rows, (T - 1)/T of a list: 4 bytes per neighbour.
  const scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  const MemoryEstimate one = estimate_memory(s, 1), two = estimate_memory(s, 2), sixteen = estimate_memory(s, 16);
  const double list = 4.0 * one.neighbours_per_particle * static_cast<double>(one.particles);
  EXPECT_EQ(two.store, one.store);
  EXPECT_EQ(two.analysis, one.analysis);
  EXPECT_NEAR(static_cast<double>(two.neighbours - one.neighbours), list / 2.0, 2.0);
  EXPECT_NEAR(static_cast<double>(sixteen.neighbours - one.neighbours), list * 15.0 / 16.0, 2.0);
  EXPECT_EQ(sixteen.threads, 16);
  const MemoryEstimate none = estimate_memory(s, 0);
  EXPECT_EQ(none.threads, 1);
  EXPECT_EQ(none.neighbours, one.neighbours);
  // Without a count, the process's: what `molten run` and `molten info` check.
  const int here = omp_get_max_threads();
  EXPECT_EQ(estimate_memory(s).threads, here);
  EXPECT_EQ(estimate_memory(s).neighbours, estimate_memory(s, here).neighbours);
}

TEST(CheckMemory, RefusesWithTheEstimateAndTheLimit) {
  const scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  const MemoryEstimate e = estimate_memory(s, 2);
  EXPECT_NO_THROW(check_memory(s, e, {e.total(), "test"}));
  try {
    check_memory(s, e, {e.total() - 1, "--memory-limit tiny"});
    FAIL() << "a scene one byte over the limit was accepted";
  } catch (const MemoryLimitError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("heat_bar"), std::string::npos) << what;
    EXPECT_NE(what.find(format_bytes(e.total())), std::string::npos) << what;
    EXPECT_NE(what.find("--memory-limit tiny"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(e.particles) + " particles"), std::string::npos) << what;
    EXPECT_NE(what.find("on " + describe_parts(e)), std::string::npos) << what;
  }
}

TEST(CheckMemory, DescribesTheThreadsAndEachPart) {
  const scene::Scene s = scene::read_scene_file((testing::scenes_dir() / "heat_bar.toml").string());
  const MemoryEstimate two = estimate_memory(s, 2);
  const std::string parts = describe_parts(two);
  EXPECT_EQ(parts.rfind("2 threads (", 0), 0u) << parts;
  for (const std::uint64_t bytes : {two.store, two.neighbours, two.analysis, two.checkpoint}) {
    EXPECT_NE(parts.find(format_bytes(bytes)), std::string::npos) << parts;
  }
  const std::string one = describe_parts(estimate_memory(s, 1));
  EXPECT_EQ(one.rfind("1 thread (", 0), 0u) << one;
}

TEST(AvailableMemory, ReadsTheMachine) {
  const std::optional<MemoryLimit> limit = available_memory();
  ASSERT_TRUE(limit.has_value());  // Linux always has /proc/meminfo
  EXPECT_GT(limit->bytes, 1ULL << 20);
  EXPECT_FALSE(limit->source.empty());
}

}  // namespace
}  // namespace molten
