#include "memory_estimate.hpp"

#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "cell_grid.hpp"
#include "particle_store.hpp"
#include "scene/scene_builder.hpp"

namespace molten {
namespace {

// Per-particle bytes of each structure, from the types in particle_store.hpp,
// neighbour_list.hpp and cell_grid.hpp.
constexpr double kStoreColumns = 14 * sizeof(double) + sizeof(std::int32_t) + sizeof(ParticleId);
constexpr double kListFixed = sizeof(std::size_t)          // CSR offset
                              + 3 * sizeof(double)         // position at the last build
                              + sizeof(std::uint8_t)       // whether the row may need an image
                              + 2 * sizeof(std::uint32_t)  // grid: cell of each particle, cell order
                              + CellGrid::max_cells_per_particle * sizeof(std::size_t);  // cell starts, at the cap
constexpr double kBond = 2 * sizeof(ParticleId);
// Lists' indices at a rebuild's peak, on T threads: one that reallocates the
// storage holds the old storage (where thread 0's rows are in it), the new one
// and the other threads' new rows, (T - 1)/T of a list written where the
// blocks split evenly (their segments reserve 1/16 more, untouched unless
// filled); a thread 0 that scans fewer takes it towards 3.
constexpr double list_peak(int threads) { return 2.0 + (threads - 1.0) / threads; }
// Alive with them: the build's cell-ordered copies of x, y, z and the indices,
// and the cells' bounding boxes at the grid's cap.
constexpr double kBuildScratch =
    3 * sizeof(double) + sizeof(std::uint32_t) + CellGrid::max_cells_per_particle * 6 * sizeof(double);
// The bonds' std::vector grows geometrically, to up to twice its size.
constexpr double kBondGrowth = 2.0;

// Particles per unit volume of FCC and HCP, and per unit area of a hexagonal
// sheet, with nearest neighbours at r_o = 1.
const double kDensity3d = std::numbers::sqrt2;
const double kDensity2d = 2.0 / std::numbers::sqrt3;

bool is_sheet(const scene::Body& b) { return b.shape == scene::BodyShape::sheet; }

// Particles in a body, without building it: exact for lattices, the lattice
// density times the volume for a sphere (carving it would allocate a block
// about eight times its size), read from the file for data.
double body_particles(const scene::Scene& scene, const scene::Body& b) {
  const double r_o = scene.model.material.r_o;
  switch (b.shape) {
    case scene::BodyShape::block:
      return static_cast<double>(b.cells[0]) * b.cells[1] * b.cells[2] * 4.0;
    case scene::BodyShape::sheet:
      return static_cast<double>(b.cells[0]) * b.cells[1] * 2.0;
    case scene::BodyShape::sphere:
      return kDensity3d * 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius / r_o, 3);
    case scene::BodyShape::data: {
      scene::Scene one = scene;
      one.bodies = {b};
      return static_cast<double>(scene::count_particles(one));
    }
  }
  return 0.0;
}

// The sphere builder's lattice block (scene_builder.cpp), alive while the sphere is carved.
double carving_block(const scene::Scene& scene, const scene::Body& b) {
  if (b.shape != scene::BodyShape::sphere) return 0.0;
  const double n = std::ceil(2.0 * b.radius / scene.model.material.r_o) + 2.0;
  return 4.0 * n * n * n;
}

std::optional<std::uint64_t> read_number(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text)) return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;  // "max": no limit
  return value;
}

// Room left under the process's cgroup v2 memory.max, if it sets one.
std::optional<std::uint64_t> cgroup_room() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) != 0) continue;  // the v2 hierarchy's line
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    const std::optional<std::uint64_t> max = read_number(dir + "/memory.max");
    if (!max) return std::nullopt;
    const std::uint64_t used = read_number(dir + "/memory.current").value_or(0);
    return *max > used ? *max - used : 0;
  }
  return std::nullopt;
}

}  // namespace

MemoryEstimate estimate_memory(const scene::Scene& scene, int threads) {
  double particles = 0.0, sheet_particles = 0.0, block = 0.0;
  for (const scene::Body& b : scene.bodies) {
    const double n = body_particles(scene, b);
    particles += n;
    if (is_sheet(b)) sheet_particles += n;
    block = std::max(block, carving_block(scene, b));
  }
  MemoryEstimate e;
  e.particles = static_cast<std::size_t>(std::llround(particles));
  e.threads = std::max(threads, 1);
  if (particles == 0.0) return e;

  const double range = (scene.model.cutoff() + scene.neighbours.skin) / scene.model.material.r_o;
  const double in_volume = kDensity3d * 4.0 / 3.0 * std::numbers::pi * range * range * range;
  const double in_plane = kDensity2d * std::numbers::pi * range * range;
  const double sheets = sheet_particles / particles;
  e.neighbours_per_particle = std::min((1.0 - sheets) * in_volume + sheets * in_plane, particles - 1.0);
  // First shell: the bonds within 1.2 r_o the runner compares against (12 in a volume, 6 in a sheet), once each.
  const double bonds = ((1.0 - sheets) * 12.0 + sheets * 6.0) / 2.0;

  // Scenes never ask for the optional per-particle sigma and k columns.
  const bool parallel = scene.path == Path::parallel;
  // ParticleStore::pair_records, which only the hand-vectorised kernel (the
  // parallel path, in either precision) fills, two records a particle with pair damping.
  const double records =
      parallel ? static_cast<double>(pair_record_doubles(1, scene.model.pair_damping > 0.0) * sizeof(double)) : 0.0;
  const double store = kStoreColumns + records;
  const double list =
      kListFixed + kBuildScratch + list_peak(e.threads) * sizeof(std::uint32_t) * e.neighbours_per_particle;
  const double analysis = kBondGrowth * kBond * bonds + sizeof(double);
  // A checkpoint write holds the run state (a store copy and the built
  // positions), the writer's own copy of the store and the serialised payload.
  const double checkpoint = 3.0 * store + 2.0 * 3.0 * sizeof(double);
  // Building holds the store being filled and a sphere's carving block, then a
  // probe Simulation's copy of the store (heat substeps "auto"); the larger of
  // the two transients sets the peak.
  const double build_peak = std::max(block * store, store * particles) / particles;
  e.store = static_cast<std::uint64_t>(store * particles);
  e.neighbours = static_cast<std::uint64_t>(list * particles);
  e.analysis = static_cast<std::uint64_t>(analysis * particles);
  e.checkpoint = static_cast<std::uint64_t>(std::max(checkpoint, build_peak) * particles);
  return e;
}

MemoryEstimate estimate_memory(const scene::Scene& scene) { return estimate_memory(scene, omp_get_max_threads()); }

std::uint64_t parse_memory_size(std::string_view text) {
  const auto invalid = [&](const char* why) {
    return std::invalid_argument(fmt::format("memory size '{}': {} (expected e.g. 8G, 500M, 1.5G or bytes)", text, why));
  };
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end == text.data()) throw invalid("not a number");
  std::string unit(end, text.data() + text.size());
  std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return std::toupper(c); });
  if (!unit.empty() && unit.back() == 'B') unit.pop_back();
  if (unit.size() > 1 && unit.back() == 'I') unit.pop_back();
  static constexpr std::string_view kUnits = "KMGT";
  double scale = 1.0;
  if (!unit.empty()) {
    const std::size_t power = kUnits.find(unit);
    if (unit.size() != 1 || power == std::string_view::npos) throw invalid("unknown unit");
    scale = std::pow(1024.0, static_cast<double>(power + 1));
  }
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 1.0) throw invalid("must be at least one byte");
  if (bytes >= 0x1p64) throw invalid("larger than 2^64 bytes");
  return static_cast<std::uint64_t>(bytes);
}

std::optional<MemoryLimit> available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  std::optional<std::uint64_t> available;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") {
      available = kib * 1024;
      break;
    }
  }
  if (!available) return std::nullopt;
  if (const std::optional<std::uint64_t> room = cgroup_room(); room && *room < *available) {
    return MemoryLimit{*room, "the memory left under this process's cgroup memory.max"};
  }
  return MemoryLimit{*available, "MemAvailable in /proc/meminfo"};
}

void check_memory(const scene::Scene& scene, const MemoryEstimate& e, const MemoryLimit& limit) {
  if (e.total() <= limit.bytes) return;
  throw MemoryLimitError(fmt::format(
      "scene \"{}\" ({}) needs an estimated {} for {} particles on {}, more than the {} limit ({}); use a smaller "
      "--scale or scene, or raise --memory-limit",
      scene.name, scene.file, format_bytes(e.total()), e.particles, describe_parts(e), format_bytes(limit.bytes),
      limit.source));
}

std::string describe_parts(const MemoryEstimate& e) {
  return fmt::format("{} thread{} (store {}, neighbour lists {}, analysis {}, checkpoint and build copies {})",
                     e.threads, e.threads == 1 ? "" : "s", format_bytes(e.store), format_bytes(e.neighbours),
                     format_bytes(e.analysis), format_bytes(e.checkpoint));
}

std::string format_bytes(std::uint64_t bytes) {
  static constexpr const char* kNames[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return fmt::format("{} bytes", bytes);
  double value = static_cast<double>(bytes) / 1024.0;
  std::size_t unit = 0;
  while (value >= 1024.0 && unit + 1 < std::size(kNames)) {
    value /= 1024.0;
    ++unit;
  }
  return fmt::format("{:.3g} {}", value, kNames[unit]);
}

}  // namespace molten
