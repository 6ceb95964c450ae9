#include "io/checkpoint.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/parse_error.hpp"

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

}  // namespace molten::io
