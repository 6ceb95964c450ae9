// File formats: exact round trips through XYZ and LAMMPS data, a data file in
// LAMMPS' own style, malformed input of every reader named by file and line,
// the VTK layout, atomic writes into unwritable places, and the CSV table.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/frame.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/lammps_data.hpp"
#include "core/io/parse_error.hpp"
#include "core/io/vtk.hpp"
#include "core/io/xyz.hpp"
#include "systems.hpp"

namespace molten {
namespace {

namespace fs = std::filesystem;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// An FCC block with psi, velocities and several masses, a few values that
// need every digit (and a subnormal, and -0), stored out of id order.
testing::System sample() {
  testing::System s = testing::fcc_system(2, true);
  ParticleStore& p = s.store;
  for (std::size_t i = 0; i < p.size(); ++i) p.mass[i] = 1.0 + 0.5 * static_cast<double>(i % 3);
  p.add({Vec3(1.0 / 3.0, 0.1 + 0.2, 1e-17), Vec3(-0.0, 5e-324, -1e300), 1.0 / 3.0, 2.0 / 3.0, 0});
  p.add({Vec3(2.5, 2.5, 2.5), Vec3(1e-310, 0.0, 7.0), 1.0, 5e-324, 0});
  std::vector<std::uint32_t> reversed(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) reversed[i] = static_cast<std::uint32_t>(p.size() - 1 - i);
  p.permute(reversed);
  return s;
}

void expect_same(const ParticleStore& a, const ParticleStore& b, bool psi, bool mass) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.id[i], b.id[i]) << "particle " << i;
    for (auto column : {&ParticleStore::x, &ParticleStore::y, &ParticleStore::z, &ParticleStore::vx,
                        &ParticleStore::vy, &ParticleStore::vz}) {
      EXPECT_EQ(bits((a.*column)[i]), bits((b.*column)[i])) << "particle " << i;
    }
    if (psi) {
      EXPECT_EQ(bits(a.psi[i]), bits(b.psi[i])) << "particle " << i;
    }
    if (mass) {
      EXPECT_EQ(bits(a.mass[i]), bits(b.mass[i])) << "particle " << i;
    }
  }
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class FileFormats : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / fmt::format("molten_test_io_{}_{}", ::getpid(), info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  [[nodiscard]] fs::path file(const std::string& name) const { return dir_ / name; }
  fs::path write_text(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

  // `read` must throw ParseError at `line`, with the file, the line and `words` in its message.
  static void expect_parse_error(const std::function<void()>& read, const fs::path& path, std::size_t line,
                                 const std::string& words) {
    try {
      read();
      ADD_FAILURE() << "no ParseError; expected '" << words << "' at line " << line;
    } catch (const io::ParseError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.line(), line) << what;
      EXPECT_EQ(e.file(), path) << what;
      EXPECT_EQ(what.rfind(fmt::format("{}:{}: ", path.string(), line), 0), 0u) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

// --- extended XYZ ---

TEST_F(FileFormats, XyzRoundTripIsBitExact) {
  testing::System s = sample();
  const Box box(s.box.lo(), s.box.hi(), {true, true, false});
  io::write_xyz(file("a.xyz"), FrameView{s.store, box, 1234567, 0.1 + 0.2, 2.0});
  const io::XyzFrame back = io::read_xyz(file("a.xyz"));
  expect_same(s.store, back.store, true, false);
  EXPECT_EQ(back.step, 1234567);
  EXPECT_EQ(bits(back.time), bits(0.1 + 0.2));
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(back.box.lo()[a], box.lo()[a]);
    EXPECT_EQ(back.box.hi()[a], box.hi()[a]);
    EXPECT_EQ(back.box.periodic(a), box.periodic(a));
  }
}

TEST_F(FileFormats, XyzCommentLineFollowsExtendedXyz) {
  testing::System s = sample();
  const Box box(Vec3(-1.0, 0.0, 2.0), Vec3(3.0, 4.0, 10.0), {true, false, true});
  const FrameView frame{s.store, box, 7, 0.5, 2.0};
  io::write_xyz(file("b.xyz"), frame);
  const std::vector<std::string> lines = lines_of(file("b.xyz"));
  ASSERT_EQ(lines.size(), s.store.size() + 2);
  EXPECT_EQ(lines[0], std::to_string(s.store.size()));
  EXPECT_EQ(lines[1],
            "Lattice=\"4 0 0 0 4 0 0 0 8\" Origin=\"-1 0 2\" "
            "Properties=id:I:1:pos:R:3:velo:R:3:psi:R:1:temperature:R:1 pbc=\"T F T\" Time=0.5 Step=7");
  std::istringstream row(lines[2]);
  std::vector<double> values;
  for (double v; row >> v;) values.push_back(v);
  ASSERT_EQ(values.size(), 9u);
  EXPECT_EQ(values[0], static_cast<double>(s.store.id[0]));
  EXPECT_EQ(values[8], frame.temperature(0));
  EXPECT_EQ(values[8], s.store.psi[0] / (2.0 * s.store.mass[0]));
}

TEST_F(FileFormats, XyzReadsOvitoStyleFileWithoutIds) {
  const fs::path path = write_text("c.xyz",
                                   "2\n"
                                   "Properties=species:S:1:pos:R:3:velo:R:3 Lattice=\"5.0 0 0 0 6 0 0 0 7e0\"\n"
                                   "Ar 0.5 1.5 2.5 0.1 0.2 0.3\n"
                                   "Ar\t1 2 3 0 0 -0.5\r\n"
                                   "\n");
  const io::XyzFrame f = io::read_xyz(path);
  ASSERT_EQ(f.store.size(), 2u);
  EXPECT_EQ(f.store.id[0], 0);
  EXPECT_EQ(f.store.id[1], 1);
  EXPECT_EQ(f.store.y[0], 1.5);
  EXPECT_EQ(f.store.vz[1], -0.5);
  EXPECT_EQ(f.store.psi[1], 0.0);
  EXPECT_EQ(f.box.hi()[2], 7.0);
  EXPECT_TRUE(f.box.periodic(0) && f.box.periodic(1) && f.box.periodic(2));  // ASE's default with a Lattice
}

TEST_F(FileFormats, XyzMalformedInputNamesFileAndLine) {
  const std::string comment =
      "Lattice=\"4 0 0 0 4 0 0 0 4\" Properties=id:I:1:pos:R:3:velo:R:3:psi:R:1:temperature:R:1\n";
  const std::string row = "0 1 1 1 0 0 0 0.5 0.5\n";
  struct Case {
    std::string text;
    std::size_t line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"", 1, "empty file"},
      {"three\n" + comment, 1, "expected an integer for the particle count, found 'three'"},
      {"3\n" + comment + row, 3, "ends after 1 of the 3 particles"},
      {"1\n" + comment + row + row, 4, "more lines follow"},
      {"1\n" + comment + "0 1 abc 1 0 0 0 0.5 0.5\n", 3, "expected a finite number for pos y, found 'abc'"},
      {"1\n" + comment + "0 1 1 1 0 0 0 0.5\n", 3,
       "expected 9 fields (id:I:1:pos:R:3:velo:R:3:psi:R:1:temperature:R:1), found 8"},
      {"1\n" + comment + "0 1 1 1 0 0 0 nan 0.5\n", 3, "finite number for psi"},
      {"2\n" + comment + row + row, 4, "id 0 appears twice (first on line 3)"},
      {"1\nProperties=id:I:1:pos:R:3\n" + row, 2, "no Lattice"},
      {"1\nLattice=\"4 0 0 0 4 0 0 0 4\"\n" + row, 2, "no Properties"},
      {"1\nLattice=\"4 0 0 0 4 0 0 0 4\" Properties=id:I:1:pos:R:2\n" + row, 2, "pos must be pos:R:3"},
      {"1\nLattice=\"4 1 0 0 4 0 0 0 4\" Properties=pos:R:3\n1 1 1\n", 2, "orthorhombic"},
      {"1\nLattice=\"4 0 0 0 4 0 0 0 4 Properties=pos:R:3\n1 1 1\n", 2, "no closing"},
      {"1\nLattice=\"4 0 0 0 4 0 0 0 4\" pbc=\"T X T\" Properties=pos:R:3\n1 1 1\n", 2, "'X' is not T or F"},
      {"1000000000000\n" + comment + row, 1, "claims 1000000000000 particles but holds only"},
      {"99999999999999999999999\n" + comment + row, 1, "expected an integer"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(k);
    const fs::path path = write_text(fmt::format("bad{}.xyz", k), cases[k].text);
    expect_parse_error([&] { (void)io::read_xyz(path); }, path, cases[k].line, cases[k].words);
  }
}

// --- legacy VTK ---

TEST_F(FileFormats, VtkHasPointsVerticesAndPointData) {
  testing::System s = sample();
  const FrameView frame{s.store, s.box, 42, 1.5, 2.0};
  io::write_vtk(file("a.vtk"), frame);
  const std::vector<std::string> lines = lines_of(file("a.vtk"));
  const std::size_t n = s.store.size();
  const auto find = [&](const std::string& line) {
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (lines[k] == line) return k;
    }
    ADD_FAILURE() << "no line '" << line << "'";
    return lines.size();
  };
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[0], "# vtk DataFile Version 3.0");
  EXPECT_EQ(lines[2], "ASCII");
  EXPECT_EQ(lines[3], "DATASET POLYDATA");
  EXPECT_EQ(lines[find("TIME 1 1 double") + 1], "1.5");
  EXPECT_EQ(lines[find("CYCLE 1 1 vtktypeint64") + 1], "42");
  // Each block's header, then one line per particle holding the expected values.
  const auto block = [&](const std::string& header, std::size_t skip, auto expected) {
    const std::size_t start = find(header) + 1 + skip;
    ASSERT_LE(start + n, lines.size()) << header;
    for (std::size_t i = 0; i < n; ++i) {
      std::istringstream row(lines[start + i]);
      std::vector<double> values;
      for (std::string field; row >> field;) values.push_back(std::strtod(field.c_str(), nullptr));
      EXPECT_EQ(values, expected(i)) << header << ", particle " << i;
    }
  };
  const ParticleStore& p = s.store;
  block(fmt::format("POINTS {} double", n), 0, [&](std::size_t i) { return std::vector{p.x[i], p.y[i], p.z[i]}; });
  block(fmt::format("VERTICES {} {}", n, 2 * n), 0,
        [&](std::size_t i) { return std::vector{1.0, static_cast<double>(i)}; });
  EXPECT_NE(find(fmt::format("POINT_DATA {}", n)), lines.size());
  block("SCALARS id vtktypeint64 1", 1, [&](std::size_t i) { return std::vector{static_cast<double>(p.id[i])}; });
  block("VECTORS velocity double", 0, [&](std::size_t i) { return std::vector{p.vx[i], p.vy[i], p.vz[i]}; });
  block("SCALARS psi double 1", 1, [&](std::size_t i) { return std::vector{p.psi[i]}; });
  block("SCALARS temperature double 1", 1, [&](std::size_t i) { return std::vector{frame.temperature(i)}; });
  EXPECT_EQ(lines[find("SCALARS psi double 1") + 1], "LOOKUP_TABLE default");
}

// --- LAMMPS data ---

TEST_F(FileFormats, LammpsDataRoundTripKeepsIdsPositionsVelocitiesMasses) {
  testing::System s = sample();
  io::write_lammps_data(file("a.data"), FrameView{s.store, s.box, 10, 0.5});
  const io::LammpsData back = io::read_lammps_data(file("a.data"));
  expect_same(s.store, back.store, false, true);
  EXPECT_EQ(back.type_masses, (std::vector<double>{1.0 / 3.0, 1.0, 1.5, 2.0}));
  for (std::size_t i = 0; i < back.store.size(); ++i) EXPECT_EQ(back.store.psi[i], 0.0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(back.box.lo()[a], s.box.lo()[a]);
    EXPECT_EQ(back.box.hi()[a], s.box.hi()[a]);
  }
  // LAMMPS ids are molten's plus one.
  const std::vector<std::string> lines = lines_of(file("a.data"));
  std::size_t atoms = 0;
  while (atoms < lines.size() && lines[atoms] != "Atoms # atomic") ++atoms;
  ASSERT_LT(atoms + 2, lines.size());
  EXPECT_EQ(lines[atoms + 2].substr(0, lines[atoms + 2].find(' ')), std::to_string(s.store.id[0] + 1));
}

TEST_F(FileFormats, LammpsDataOpenAxesEncloseEveryParticle) {
  testing::System s = testing::fcc_system(2, false);
  s.store.x[3] = s.box.hi()[0] + 2.0;
  s.store.z[5] = s.box.lo()[2] - 1.0;
  io::write_lammps_data(file("open.data"), FrameView{s.store, s.box});
  const io::LammpsData back = io::read_lammps_data(file("open.data"), {false, false, false});
  EXPECT_FALSE(back.box.any_periodic());
  const AlignedBuffer<double>* coords[] = {&s.store.x, &s.store.y, &s.store.z};
  for (int a = 0; a < 3; ++a) {
    const auto [low, high] = std::minmax_element(coords[a]->begin(), coords[a]->end());
    EXPECT_EQ(back.box.lo()[a], std::min(*low, s.box.lo()[a])) << "axis " << a;
    EXPECT_EQ(back.box.hi()[a], std::max(std::nextafter(*high, HUGE_VAL), s.box.hi()[a])) << "axis " << a;
  }
  EXPECT_GT(back.box.hi()[0], s.store.x[3]);  // LAMMPS drops atoms at x = xhi
  EXPECT_EQ(back.box.lo()[2], s.store.z[5]);
}

TEST_F(FileFormats, LammpsDataReadsWriteDataStyle) {
  const fs::path path = write_text("lmp.data",
                                   "LAMMPS data file via write_data, version 2 Aug 2023, timestep = 1000, units = lj\n"
                                   "\n"
                                   "4 atoms\n"
                                   "2 atom types\n"
                                   "\n"
                                   "0 3.3 xlo xhi\n"
                                   "0.0e+00 3.3e+00 ylo yhi\n"
                                   "-1.5 1.5 zlo zhi   # a comment\n"
                                   "\n"
                                   "Masses\n"
                                   "\n"
                                   "1 1\n"
                                   "2 2.5   # heavy\n"
                                   "\n"
                                   "Pair Coeffs # lj/cut\n"
                                   "\n"
                                   "1 1 1\n"
                                   "2 1 1.1\n"
                                   "\n"
                                   "Velocities\n"
                                   "\n"
                                   "3 0.125 0 0\n"
                                   "1 0 0 0\n"
                                   "4 0 0 -0.25\n"
                                   "2 0 1e-3 0\n"
                                   "\n"
                                   "Atoms # atomic\n"
                                   "\n"
                                   "3 1 0.5 0.5 0.5 0 0 0\n"
                                   "1 2 1.5 1.5 0.5 0 1 0\n"
                                   "\n"
                                   "4 1 3.25 0.5 -0.5 -1 0 0\n"
                                   "2 1 0.5 1.5 1.25 0 0 0\n");
  const io::LammpsData d = io::read_lammps_data(path);
  const ParticleStore& p = d.store;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ((std::vector<ParticleId>(p.id.begin(), p.id.end())), (std::vector<ParticleId>{2, 0, 3, 1}));
  EXPECT_EQ((std::vector<double>(p.mass.begin(), p.mass.end())), (std::vector<double>{1.0, 2.5, 1.0, 1.0}));
  EXPECT_EQ(p.vx[0], 0.125);
  EXPECT_EQ(p.vz[2], -0.25);
  EXPECT_EQ(p.vy[3], 1e-3);
  EXPECT_EQ(p.x[2], 3.25);
  EXPECT_EQ(d.type_masses, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(d.box.lo()[2], -1.5);
  EXPECT_EQ(d.box.hi()[1], 3.3);
}

TEST_F(FileFormats, LammpsDataMalformedInputNamesFileAndLine) {
  const std::string header = "title\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\n";
  const std::string masses = "Masses\n\n1 1.0\n\n";  // lines 9-11
  const std::string atoms = "Atoms # atomic\n\n1 1 1 1 1\n2 1 2 2 2\n";  // after masses: lines 13-16
  struct Case {
    std::string text;
    std::size_t line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"", 1, "empty file"},
      {header + masses + "Atoms # atomic\n\n1 1 1 1 1\n", 15, "ends after 1 of the 2 lines"},
      {header + masses + atoms + "3 1 3 3 3\n", 17, "more lines than the 2"},
      {header + masses + "Atoms\n\n1 1 1 1 1\n2 1 2 x 2\n", 16, "expected a finite number for y, found 'x'"},
      {header + masses + "Atoms\n\n1 1 1 1 1\n2 1.5 2 2 2\n", 16, "expected an integer for atom type"},
      {header + masses + "Atoms\n\n1 1 1 1 1\n2 3 2 2 2\n", 16, "atom type 3 is not in 1..1"},
      {header + masses + "Atoms\n\n1 1 1 1 1\n1 1 2 2 2\n", 16, "atom id 1 appears twice (first on line 15)"},
      {header + atoms, 12, "no Masses section"},
      {header + masses, 12, "no Atoms section"},
      {header + masses + "Atoms # full\n\n1 1 1 1 0 1 1\n", 13, "atom_style 'full'"},
      {header + masses + atoms + "\nBonds\n\n1 1 1 2\n", 18, "unsupported section 'Bonds'"},
      {header + masses + atoms + "\nVelocities\n\n1 0 0 0\n7 0 0 0\n", 21, "atom id 7 is not in the Atoms section"},
      {"title\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 0.5 0 xy xz yz\n", 6, "triclinic"},
      {"title\n\n2 atoms\n1 atom types\n4 0 xlo xhi\n", 5, "lo 4 is not below hi 0"},
      {"title\n\n2 atoms\n1 atom types\n2 bonds\n", 5, "'bonds' is not zero"},
      {"title\n\n100000000000 atoms\n1 atom types\n" + masses + atoms, 3,
       "declares 100000000000 atoms but the file holds only"},
      {"title\n\n2 atoms\n9000000000000000000 atom types\n" + masses, 4, "atom types but the file holds only"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(k);
    const fs::path path = write_text(fmt::format("bad{}.data", k), cases[k].text);
    expect_parse_error([&] { (void)io::read_lammps_data(path); }, path, cases[k].line, cases[k].words);
  }
}

TEST_F(FileFormats, ReadersGiveFileErrorForMissingFiles) {
  EXPECT_THROW((void)io::read_xyz(file("none.xyz")), io::FileError);
  EXPECT_THROW((void)io::read_lammps_data(file("none.data")), io::FileError);
  EXPECT_THROW((void)io::read_xyz(dir_), io::FileError);
}

// --- atomic writes ---

TEST_F(FileFormats, UnwritablePlacesGiveFileErrorAndLeaveNoFile) {
  testing::System s = sample();
  const FrameView frame{s.store, s.box};
  write_text("plain_file", "not a folder\n");
  fs::create_directory(file("taken.xyz"));  // a folder where the output should go: rename fails
  const std::vector<std::function<void(const fs::path&)>> writers = {
      [&](const fs::path& p) { io::write_xyz(p, frame); },
      [&](const fs::path& p) { io::write_vtk(p, frame); },
      [&](const fs::path& p) { io::write_lammps_data(p, frame); },
  };
  for (const auto& write : writers) {
    for (const fs::path& target : {file("missing") / "out", file("plain_file") / "out", file("taken.xyz")}) {
      try {
        write(target);
        ADD_FAILURE() << "no FileError for " << target;
      } catch (const io::FileError& e) {
        // write_atomically names the temporary file beside the target, or the target itself.
        EXPECT_NE(std::string(e.what()).find(target.parent_path().string()), std::string::npos) << e.what();
      }
    }
  }
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_)) left.push_back(entry.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"plain_file", "taken.xyz"}));  // no temporary files
  EXPECT_TRUE(fs::is_empty(file("taken.xyz")));
}

// --- CSV table ---

TEST_F(FileFormats, CsvTableWritesHeaderOnceAndFlushesEachRow) {
  io::CsvTable table(file("e.csv"), {"step", "time", "energy"});
  EXPECT_EQ(lines_of(file("e.csv")), (std::vector<std::string>{"step,time,energy"}));
  table.append({0.0, 0.0, -1.0 / 3.0});
  const std::vector<double> row{10.0, 0.1 + 0.2, 5e-324};
  table.append(row);
  EXPECT_EQ(table.rows(), 2u);
  // Read while the table is still open: both rows are already in the file.
  const std::vector<std::string> lines = lines_of(file("e.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "step,time,energy");
  EXPECT_EQ(lines[1], "0,0,-0.3333333333333333");
  std::vector<double> back;
  std::istringstream fields(lines[2]);
  for (std::string f; std::getline(fields, f, ',');) back.push_back(std::strtod(f.c_str(), nullptr));
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(bits(back[k]), bits(row[k]));
  EXPECT_THROW(table.append({1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(lines_of(file("e.csv")).size(), 3u);
}

TEST_F(FileFormats, CsvTableRefusesUnwritablePathsAndBadNames) {
  const fs::path missing = file("missing") / "e.csv";
  try {
    io::CsvTable table(missing, {"a"});
    ADD_FAILURE() << "no FileError";
  } catch (const io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file("missing")));
  EXPECT_THROW(io::CsvTable(file("n.csv"), {"a,b"}), std::invalid_argument);
  EXPECT_THROW(io::CsvTable(file("n.csv"), {}), std::invalid_argument);
}

}  // namespace
}  // namespace molten
