// Checkpoints: round trip, bitwise resume, and refusal of damaged or foreign files.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/checkpoint.hpp"
#include "io/parse_error.hpp"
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
