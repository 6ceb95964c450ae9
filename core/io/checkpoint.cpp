#include "io/checkpoint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>

#include "io/atomic_file.hpp"
#include "io/parse_error.hpp"
#include "scene/scene.hpp"

namespace molten::io {
namespace {

constexpr char kMagic[8] = {'M', 'O', 'L', 'T', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 4;

class Writer {
 public:
  template <class T>
  void value(T v) {
    append(&v, sizeof(T));
  }
  template <class T>
  void array(const T* data, std::size_t n) {
    append(data, n * sizeof(T));
  }
  void text(const std::string& s) {
    value<std::uint64_t>(s.size());
    array(s.data(), s.size());
  }
  void doubles(const std::vector<double>& v) {
    value<std::uint64_t>(v.size());
    array(v.data(), v.size());
  }
  [[nodiscard]] const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void append(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    std::memcpy(bytes_.data() + at, p, n);
  }
  std::vector<unsigned char> bytes_;
};

// Bounds-checked reading of the payload: a claimed count is checked against
// the bytes left before anything is allocated.
class Reader {
 public:
  Reader(const std::vector<unsigned char>& bytes, const std::filesystem::path& file) : bytes_(bytes), file_(file) {}
  template <class T>
  T value(const char* what) {
    T v;
    take(&v, sizeof(T), what);
    return v;
  }
  template <class T>
  void array(T* out, std::size_t n, const char* what) {
    if (n > (bytes_.size() - at_) / sizeof(T)) fail(what);
    take(out, n * sizeof(T), what);
  }
  std::string text(const char* what) {
    const auto n = value<std::uint64_t>(what);
    if (n > bytes_.size() - at_) fail(what);
    std::string s(n, '\0');
    take(s.data(), n, what);
    return s;
  }
  std::vector<double> doubles(const char* what) {
    const auto n = value<std::uint64_t>(what);
    if (n > (bytes_.size() - at_) / sizeof(double)) fail(what);
    std::vector<double> v(n);
    take(v.data(), n * sizeof(double), what);
    return v;
  }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(const char* what) const {
    throw ParseError(file_, 0, std::string("damaged checkpoint: it ends inside ") + what);
  }

 private:
  void take(void* out, std::size_t n, const char* what) {
    if (n > bytes_.size() - at_) fail(what);
    if (n == 0) return;  // an empty column's data() is null, which memcpy must not get even for 0 bytes
    std::memcpy(out, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::vector<unsigned char>& bytes_;
  const std::filesystem::path& file_;
  std::size_t at_ = 0;
};

template <class F>
void for_each_column(ParticleStore& s, F&& f) {
  for (AlignedBuffer<double>* c : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.mass, &s.psi,
                                   &s.heat_rate, &s.theta, &s.n_neighbours}) {
    f(*c);
  }
  f(s.material);
  f(s.id);
  if (s.has_specific_heat()) f(s.specific_heat);
  if (s.has_conductivity()) f(s.conductivity);
}

std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp) {
  Writer w;
  w.text(cp.scene);
  w.value(cp.dt);
  ParticleStore store = cp.state.store;
  w.value<std::uint64_t>(store.size());
  w.value<std::uint8_t>(store.has_specific_heat());
  w.value<std::uint8_t>(store.has_conductivity());
  for_each_column(store, [&w](const auto& column) { w.array(column.data(), column.size()); });
  w.value<std::int64_t>(cp.state.step);
  w.value(cp.state.time);
  w.value<std::int64_t>(cp.state.list_builds);
  w.array(cp.state.built_x.data(), cp.state.built_x.size());
  w.array(cp.state.built_y.data(), cp.state.built_y.size());
  w.array(cp.state.built_z.data(), cp.state.built_z.size());
  w.doubles(cp.state.ledger);
  w.doubles(cp.state.source_power);

  const std::vector<unsigned char>& payload = w.bytes();
  Writer header;
  header.array(kMagic, sizeof(kMagic));
  header.value(kCheckpointVersion);
  header.value(kByteOrder);
  header.value<std::uint64_t>(payload.size());
  header.value(crc32(payload.data(), payload.size()));
  write_atomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(header.bytes().data()), static_cast<std::streamsize>(header.bytes().size()));
    out.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(payload.size()));
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open checkpoint " + path.string());
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec || file_size < kHeaderBytes) throw ParseError(path, 0, "not a molten checkpoint (too short for its header)");

  std::array<unsigned char, kHeaderBytes> head{};
  in.read(reinterpret_cast<char*>(head.data()), kHeaderBytes);
  if (std::memcmp(head.data(), kMagic, sizeof(kMagic)) != 0) {
    throw ParseError(path, 0, "not a molten checkpoint (its first bytes are not MOLTCKPT)");
  }
  std::uint32_t version = 0, order = 0, crc = 0;
  std::uint64_t payload_bytes = 0;
  std::memcpy(&version, head.data() + 8, 4);
  std::memcpy(&order, head.data() + 12, 4);
  std::memcpy(&payload_bytes, head.data() + 16, 8);
  std::memcpy(&crc, head.data() + 24, 4);
  if (order != kByteOrder) throw ParseError(path, 0, "checkpoint written on a machine of the other byte order");
  if (version != kCheckpointVersion) {
    throw ParseError(path, 0, "checkpoint format version " + std::to_string(version) + "; this molten reads version " +
                                  std::to_string(kCheckpointVersion));
  }
  if (payload_bytes != file_size - kHeaderBytes) {
    throw ParseError(path, 0, "damaged checkpoint: the header announces " + std::to_string(payload_bytes) +
                                  " bytes of state, the file holds " + std::to_string(file_size - kHeaderBytes));
  }
  std::vector<unsigned char> payload(payload_bytes);
  in.read(reinterpret_cast<char*>(payload.data()), static_cast<std::streamsize>(payload_bytes));
  if (!in || crc32(payload.data(), payload.size()) != crc) {
    throw ParseError(path, 0, "damaged checkpoint: checksum mismatch");
  }

  Reader r(payload, path);
  Checkpoint cp;
  cp.scene = r.text("the scene name");
  cp.dt = r.value<double>("the time step");
  const auto n = r.value<std::uint64_t>("the particle count");
  const bool sigma = r.value<std::uint8_t>("the column flags") != 0;
  const bool k = r.value<std::uint8_t>("the column flags") != 0;
  // Each particle needs at least 14 doubles, an int32 and an int64 in the payload.
  if (n > payload.size() / (14 * sizeof(double) + 12)) r.fail("the particle columns");
  ParticleStore store(OptionalColumns{sigma, k});
  store.resize(n);
  for_each_column(store, [&r](auto& column) { r.array(column.data(), column.size(), "the particle columns"); });
  // The store hands out id max + 1 next, which must stay representable.
  for (const ParticleId pid : store.id) {
    if (pid == std::numeric_limits<ParticleId>::max()) {
      throw ParseError(path, 0, "damaged checkpoint: particle id " + std::to_string(pid) + " is too large");
    }
  }
  store.sync_next_id();
  RunState& s = cp.state;
  s.store = std::move(store);
  s.step = r.value<std::int64_t>("the step");
  s.time = r.value<double>("the time");
  s.list_builds = r.value<std::int64_t>("the neighbour-list state");
  s.built_x.resize(n);
  s.built_y.resize(n);
  s.built_z.resize(n);
  r.array(s.built_x.data(), n, "the neighbour-list state");
  r.array(s.built_y.data(), n, "the neighbour-list state");
  r.array(s.built_z.data(), n, "the neighbour-list state");
  s.ledger = r.doubles("the heat ledger");
  s.source_power = r.doubles("the heat ledger");
  if (!r.done()) throw ParseError(path, 0, "damaged checkpoint: bytes left over after the state");
  return cp;
}

void validate_against(const Checkpoint& cp, const scene::Scene& scene, const ParticleStore& built,
                      const std::filesystem::path& file) {
  const auto mismatch = [&file](const std::string& problem) {
    throw std::invalid_argument(fmt::format("checkpoint {}: {}", file.string(), problem));
  };
  const auto damaged = [&file](const std::string& problem) {
    throw ParseError(file, 0, "damaged checkpoint: " + problem);
  };
  if (cp.scene != scene.name) mismatch(fmt::format("written by scene \"{}\", not \"{}\"", cp.scene, scene.name));
  if (cp.dt != scene.integrator.dt) {
    mismatch(fmt::format("written with dt = {}, the scene has dt = {}", cp.dt, scene.integrator.dt));
  }
  const RunState& s = cp.state;
  const ParticleStore& p = s.store;
  const std::size_t n = p.size();
  // A run never adds or removes particles: the count is the scene's.
  if (n != built.size()) mismatch(fmt::format("holds {} particles, the scene has {}", n, built.size()));
  // The scene has a per-particle column exactly where its materials differ in that quantity.
  const auto column = [&](bool saved, bool wanted, const char* what) {
    if (saved && !wanted) {
      mismatch(fmt::format("has a per-particle {0} column; the scene's materials share one {0}", what));
    }
    if (!saved && wanted) {
      mismatch(fmt::format("has no per-particle {0} column; the scene's materials differ in {0}", what));
    }
  };
  column(p.has_specific_heat(), built.has_specific_heat(), "specific heat");
  column(p.has_conductivity(), built.has_conductivity(), "conductivity");
  if (s.built_x.size() != n || s.built_y.size() != n || s.built_z.size() != n) {
    damaged("the neighbour-list build positions do not match the particle count");
  }
  if (s.step < 0) damaged(fmt::format("step {} is negative", s.step));
  if (!(s.time >= 0.0) || !std::isfinite(s.time)) damaged(fmt::format("time {} is negative or not finite", s.time));
  if (s.list_builds < 0) damaged(fmt::format("neighbour-list build count {} is negative", s.list_builds));
  const std::size_t entries = HeatLedger(scene.environment.objects, scene.environment.heat).size();
  if (s.ledger.size() != entries) {
    mismatch(fmt::format("its heat ledger has {} entries, the scene's has {} (conduction, dissipation, and one per "
                         "heated object and heat source)",
                         s.ledger.size(), entries));
  }
  // The sources' power is empty until heat is first computed, then one value per ledger entry.
  if (!s.source_power.empty() && s.source_power.size() != entries) {
    mismatch(fmt::format("it holds the power of {} heat-ledger entries, the scene has {}", s.source_power.size(),
                         entries));
  }
  for (std::size_t k = 0; k < entries; ++k) {
    if (!std::isfinite(s.ledger[k])) damaged(fmt::format("heat-ledger entry {} is {}", k, s.ledger[k]));
    if (k < s.source_power.size() && !std::isfinite(s.source_power[k])) {
      damaged(fmt::format("the power of heat-ledger entry {} is {}", k, s.source_power[k]));
    }
  }

  // Ids survive reordering, so the checkpoint holds the scene's ids, each once.
  std::vector<ParticleId> ids(built.id.begin(), built.id.end());
  std::sort(ids.begin(), ids.end());
  std::vector<bool> seen(n, false);
  const std::size_t materials = scene.model.material_count();
  const std::pair<const char*, const double*> finite[] = {
      {"position x", p.x.data()},
      {"position y", p.y.data()},
      {"position z", p.z.data()},
      {"velocity x", p.vx.data()},
      {"velocity y", p.vy.data()},
      {"velocity z", p.vz.data()},
      {"force x", p.fx.data()},
      {"force y", p.fy.data()},
      {"force z", p.fz.data()},
      {"psi", p.psi.data()},
      {"heat rate", p.heat_rate.data()},
      {"theta", p.theta.data()},
      {"neighbour count", p.n_neighbours.data()},
      {"neighbour-list build position x", s.built_x.data()},
      {"neighbour-list build position y", s.built_y.data()},
      {"neighbour-list build position z", s.built_z.data()}};
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleId pid = p.id[i];
    const auto at = std::lower_bound(ids.begin(), ids.end(), pid);
    if (at == ids.end() || *at != pid) {
      mismatch(fmt::format("particle id {} is not one of the scene's (ids {} to {})", pid, ids.front(), ids.back()));
    }
    const auto k = static_cast<std::size_t>(at - ids.begin());
    if (seen[k]) damaged(fmt::format("particle id {} appears twice", pid));
    seen[k] = true;
    const std::int32_t m = p.material[i];
    if (m < 0) damaged(fmt::format("particle id {} has material index {}", pid, m));
    if (static_cast<std::size_t>(m) >= materials) {
      mismatch(fmt::format("particle id {} has material index {}, the scene has {} material{}", pid, m, materials,
                           materials == 1 ? "" : "s"));
    }
    if (!(p.mass[i] > 0.0) || !std::isfinite(p.mass[i])) {
      damaged(fmt::format("particle id {} has mass {} (it must be positive and finite)", pid, p.mass[i]));
    }
    for (const auto& [what, values] : finite) {
      if (!std::isfinite(values[i])) damaged(fmt::format("particle id {} has {} {}", pid, what, values[i]));
    }
    if (p.has_specific_heat() && !(p.specific_heat[i] > 0.0 && std::isfinite(p.specific_heat[i]))) {
      damaged(fmt::format("particle id {} has specific heat {} (it must be positive and finite)", pid,
                          p.specific_heat[i]));
    }
    if (p.has_conductivity() && !(p.conductivity[i] >= 0.0 && std::isfinite(p.conductivity[i]))) {
      damaged(fmt::format("particle id {} has conductivity {} (it must be >= 0 and finite)", pid, p.conductivity[i]));
    }
  }
}

}  // namespace molten::io
