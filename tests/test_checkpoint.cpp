// Checkpoints: round trip, bitwise resume, refusal of damaged or foreign files,
// and of contents that do not fit the scene resumed with.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "io/checkpoint.hpp"
#include "io/parse_error.hpp"
#include "runner.hpp"
#include "scene/scene_builder.hpp"
#include "scene/scene_reader.hpp"
#include "small_scenes.hpp"

namespace molten {
namespace {

namespace fs = std::filesystem;

bool same_bits(const AlignedBuffer<double>& a, const AlignedBuffer<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class Checkpoints : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("molten-ckpt-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    scene_ = scene::read_scene_text(testing::kEverySourceScene, "every_source.toml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  Simulation make() const { return scene::build_simulation(scene_); }
  Simulation resume(const io::Checkpoint& cp) const {
    return Simulation::resume(cp.state, scene::build_particles(scene_).box, scene_.model, make().integrator(),
                              scene_.neighbours, scene_.path, scene_.environment);
  }
  fs::path dir_;
  scene::Scene scene_;
};

TEST_F(Checkpoints, RoundTripIsBitwise) {
  Simulation sim = make();
  sim.run(25);
  const fs::path path = dir_ / "a.ckpt";
  io::write_checkpoint(path, {scene_.name, scene_.integrator.dt, sim.state()});
  const io::Checkpoint back = io::read_checkpoint(path);
  EXPECT_EQ(back.scene, "every_source");
  EXPECT_EQ(back.dt, scene_.integrator.dt);
  EXPECT_EQ(back.state.step, 25);
  const ParticleStore& a = sim.store();
  const ParticleStore& b = back.state.store;
  EXPECT_TRUE(same_bits(a.x, b.x) && same_bits(a.vz, b.vz) && same_bits(a.fx, b.fx) && same_bits(a.psi, b.psi) &&
              same_bits(a.heat_rate, b.heat_rate) && same_bits(a.n_neighbours, b.n_neighbours));
  EXPECT_EQ(std::memcmp(a.id.data(), b.id.data(), a.size() * sizeof(ParticleId)), 0);
  EXPECT_EQ(back.state.built_x, sim.neighbours().built_x());
  EXPECT_EQ(back.state.ledger, sim.ledger().energy());
}

TEST_F(Checkpoints, ResumeContinuesBitwise) {
  // Long enough for list rebuilds and a reordering on both sides of the checkpoint.
  const long first = 130, second = 170;
  Simulation whole = make();
  whole.run(first);
  const fs::path path = dir_ / "mid.ckpt";
  io::write_checkpoint(path, {scene_.name, scene_.integrator.dt, whole.state()});
  whole.run(second);

  Simulation resumed = resume(io::read_checkpoint(path));
  resumed.run(second);
  const ParticleStore& a = whole.store();
  const ParticleStore& b = resumed.store();
  EXPECT_EQ(resumed.step_count(), first + second);
  EXPECT_EQ(resumed.neighbours().builds(), whole.neighbours().builds());
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.vx, b.vx));
  EXPECT_TRUE(same_bits(a.psi, b.psi));
  EXPECT_TRUE(same_bits(a.fz, b.fz));
  EXPECT_EQ(resumed.ledger().energy(), whole.ledger().energy());
  EXPECT_GT(whole.ledger().energy().at(2), 0.0) << "the plate should have heated the block";
  EXPECT_GT(whole.neighbours().builds(), 12) << "the lists should have been rebuilt and reordered";
}

void expect_refused(const fs::path& path, const std::string& words) {
  try {
    io::read_checkpoint(path);
    FAIL() << "expected " << path << " to be refused";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST_F(Checkpoints, DamagedOrForeignFilesAreRefused) {
  Simulation sim = make();
  const fs::path good = dir_ / "good.ckpt";
  io::write_checkpoint(good, {scene_.name, scene_.integrator.dt, sim.state()});
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return dir_ / name;
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  expect_refused(write("flipped.ckpt", flipped), "checksum");
  expect_refused(write("short.ckpt", bytes.substr(0, bytes.size() - 100)), "damaged");
  expect_refused(write("tiny.ckpt", bytes.substr(0, 10)), "not a molten checkpoint");
  expect_refused(write("foreign.ckpt", "name = \"every_source\"\n[run]\ndt = 0.01\n# a scene, not a checkpoint\n"),
                 "not a molten checkpoint");
  std::string newer = bytes;
  newer[8] = 9;  // format version 9
  expect_refused(write("newer.ckpt", newer), "format version 9");
  EXPECT_NO_THROW(io::read_checkpoint(good));
}

// A checkpoint of `state` written to dir/name, read back, and checked against `scene`.
void validate_file(const fs::path& dir, const std::string& name, const scene::Scene& scene, const RunState& state) {
  const fs::path path = dir / name;
  io::write_checkpoint(path, {scene.name, scene.integrator.dt, state});
  io::validate_against(io::read_checkpoint(path), scene, scene::build_particles(scene).store, path);
}

// Refused with an E whose message names the file and holds `words`.
template <class E>
void expect_misfit(const fs::path& dir, const std::string& name, const scene::Scene& scene, const RunState& state,
                   const std::string& words) {
  try {
    validate_file(dir, name, scene, state);
    ADD_FAILURE() << name << ": expected to be refused (" << words << ")";
  } catch (const E& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(words), std::string::npos) << name << ": " << what;
    EXPECT_NE(what.find((dir / name).string()), std::string::npos) << name << ": " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": refused with the wrong kind of error: " << e.what();
  }
}

TEST_F(Checkpoints, ContentsThatDoNotFitTheSceneAreRefused) {
  Simulation sim = make();
  sim.run(25);
  const RunState good = sim.state();
  const std::size_t i = 17;
  const std::string id = "particle id " + std::to_string(good.store.id[i]);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto changed = [&](const std::function<void(RunState&)>& change) {
    RunState s = good;
    change(s);
    return s;
  };
  using Misfit = std::invalid_argument;  // exit 2, like a checkpoint of another scene
  using Damage = io::ParseError;         // exit 3, a damaged checkpoint
  expect_misfit<Misfit>(dir_, "material.ckpt", scene_, changed([&](RunState& s) { s.store.material[i] = 5; }),
                        id + " has material index 5, the scene has 1 material");
  expect_misfit<Damage>(dir_, "negative-material.ckpt", scene_,
                        changed([&](RunState& s) { s.store.material[i] = -1; }), id + " has material index -1");
  for (const double mass : {0.0, -1.0, nan, inf}) {
    expect_misfit<Damage>(dir_, "mass.ckpt", scene_, changed([&](RunState& s) { s.store.mass[i] = mass; }),
                          id + " has mass");
  }
  expect_misfit<Damage>(dir_, "psi.ckpt", scene_, changed([&](RunState& s) { s.store.psi[i] = nan; }),
                        id + " has psi nan");
  expect_misfit<Damage>(dir_, "position.ckpt", scene_, changed([&](RunState& s) { s.store.y[i] = -inf; }),
                        id + " has position y -inf");
  expect_misfit<Damage>(dir_, "built.ckpt", scene_, changed([&](RunState& s) { s.built_z[i] = nan; }),
                        id + " has neighbour-list build position z nan");
  expect_misfit<Damage>(dir_, "twice.ckpt", scene_,
                        changed([&](RunState& s) { s.store.id[i + 1] = s.store.id[i]; }), id + " appears twice");
  expect_misfit<Misfit>(dir_, "foreign-id.ckpt", scene_, changed([&](RunState& s) { s.store.id[i] = 100000; }),
                        "particle id 100000 is not one of the scene's (ids 0 to 863)");
  expect_misfit<Misfit>(dir_, "count.ckpt", scene_, changed([](RunState& s) {
                          const std::size_t n = s.store.size() - 1;
                          s.store.resize(n);
                          s.built_x.resize(n), s.built_y.resize(n), s.built_z.resize(n);
                        }),
                        "holds 863 particles, the scene has 864");
  expect_misfit<Misfit>(dir_, "ledger.ckpt", scene_, changed([](RunState& s) { s.ledger.pop_back(); }),
                        "its heat ledger has 3 entries, the scene's has 4");
  expect_misfit<Damage>(dir_, "ledger-nan.ckpt", scene_, changed([&](RunState& s) { s.ledger[1] = nan; }),
                        "heat-ledger entry 1 is nan");
  expect_misfit<Damage>(dir_, "step.ckpt", scene_, changed([](RunState& s) { s.step = -3; }), "step -3 is negative");
  EXPECT_NO_THROW(validate_file(dir_, "good.ckpt", scene_, good));
  // The same file resumed with a scene of another name.
  scene::Scene renamed = scene_;
  renamed.name = "other";
  const fs::path path = dir_ / "good.ckpt";
  try {
    io::validate_against(io::read_checkpoint(path), renamed, scene::build_particles(renamed).store, path);
    ADD_FAILURE() << "a checkpoint of another scene was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string words = "checkpoint " + path.string() + R"(: written by scene "every_source", not "other")";
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// Two small blocks of two materials; `second` adds keys to the second material.
scene::Scene two_materials(const std::string& second) {
  return scene::read_scene_text(R"(name = "two"
[[material]]
name = "wax"
[[material]]
name = "steel"
)" + second + R"(
[[body]]
material = "wax"
cells = [2, 2, 2]
[[body]]
material = "steel"
cells = [2, 2, 2]
origin = [5, 0, 0]
[run]
dt = 0.01
)",
                                "two.toml");
}

TEST_F(Checkpoints, MaterialsAndTheirColumnsMustFitTheScene) {
  const scene::Scene same = two_materials(""), sigma = two_materials("specific_heat = 2.0"),
                     k = two_materials("conductivity = 3.0");
  const RunState plain = scene::build_simulation(same).state();
  const RunState with_sigma = scene::build_simulation(sigma).state();
  const RunState with_k = scene::build_simulation(k).state();
  ASSERT_TRUE(with_sigma.store.has_specific_heat() && !with_sigma.store.has_conductivity());
  ASSERT_TRUE(with_k.store.has_conductivity() && !plain.store.has_specific_heat());
  using Misfit = std::invalid_argument;
  expect_misfit<Misfit>(dir_, "no-sigma.ckpt", sigma, plain,
                        "has no per-particle specific heat column; the scene's materials differ in specific heat");
  expect_misfit<Misfit>(dir_, "extra-sigma.ckpt", same, with_sigma,
                        "has a per-particle specific heat column; the scene's materials share one specific heat");
  expect_misfit<Misfit>(dir_, "no-k.ckpt", k, plain, "has no per-particle conductivity column");
  RunState s = plain;
  s.store.material[3] = 2;
  const std::string id = "particle id " + std::to_string(s.store.id[3]);
  expect_misfit<Misfit>(dir_, "material.ckpt", same, s, id + " has material index 2, the scene has 2 materials");
  s = with_sigma;
  s.store.specific_heat[3] = 0.0;
  expect_misfit<io::ParseError>(dir_, "sigma-zero.ckpt", sigma, s, id + " has specific heat 0");
  s = with_k;
  s.store.conductivity[3] = -1.0;
  expect_misfit<io::ParseError>(dir_, "k-negative.ckpt", k, s, id + " has conductivity -1");
  EXPECT_NO_THROW(validate_file(dir_, "sigma.ckpt", sigma, with_sigma));
  EXPECT_NO_THROW(validate_file(dir_, "k.ckpt", k, with_k));
}

TEST_F(Checkpoints, RunSceneResumesAGoodCheckpointAndRefusesAMisfitBeforeWriting) {
  Simulation sim = make();
  sim.run(10);
  const fs::path good = dir_ / "step-10.ckpt", bad = dir_ / "bad.ckpt";
  io::write_checkpoint(good, {scene_.name, scene_.integrator.dt, sim.state()});
  RunState misfit = sim.state();
  misfit.store.material[0] = 1;
  io::write_checkpoint(bad, {scene_.name, scene_.integrator.dt, misfit});
  std::FILE* log = std::fopen("/dev/null", "w");
  ASSERT_NE(log, nullptr);
  scene::Scene s = scene_;
  s.steps = 20;
  RunOptions options;
  options.progress = false;
  options.resume = good.string();
  s.outputs.dir = (dir_ / "resumed").string();
  EXPECT_EQ(run_scene(s, options, log).step, 20);
  options.resume = bad.string();
  s.outputs.dir = (dir_ / "refused").string();
  EXPECT_THROW(run_scene(s, options, log), std::invalid_argument);
  std::fclose(log);
  EXPECT_FALSE(fs::exists(dir_ / "refused")) << "nothing is written for a checkpoint that does not fit";
}

TEST_F(Checkpoints, FailedWriteLeavesThePreviousCheckpointIntact) {
  Simulation sim = make();
  const fs::path path = dir_ / "keep.ckpt";
  io::write_checkpoint(path, {scene_.name, scene_.integrator.dt, sim.state()});
  const auto size = fs::file_size(path);
  // A folder where the file should be makes the rename fail after the data is written.
  const fs::path blocked = dir_ / "blocked.ckpt";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(io::write_checkpoint(blocked, {scene_.name, scene_.integrator.dt, sim.state()}), io::FileError);
  EXPECT_EQ(fs::file_size(path), size);
  EXPECT_NO_THROW(io::read_checkpoint(path));
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
}

TEST(Crc32, KnownValue) {
  // The standard check value of CRC-32/ISO-HDLC.
  EXPECT_EQ(io::crc32("123456789", 9), 0xCBF43926u);
}

}  // namespace
}  // namespace molten
