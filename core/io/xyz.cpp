#include "io/xyz.hpp"

#include <array>
#include <cctype>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/parse_error.hpp"

namespace molten::io {
namespace {

constexpr std::string_view kProperties = "id:I:1:pos:R:3:velo:R:3:psi:R:1:temperature:R:1";
// Output is built in memory and handed to the stream in blocks of about this size.
constexpr std::size_t kFlushBytes = 1 << 16;

bool same_key(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

struct KeyValue {
  std::string_view key;
  std::string_view value;  // empty for a bare flag
};

// Splits the comment line into key=value pairs; values may be "quoted" and
// may have blanks around '=' (ASE accepts both).
std::vector<KeyValue> parse_comment(const LineReader& in) {
  const std::string_view s = in.line();
  std::vector<KeyValue> pairs;
  std::size_t i = 0;
  const auto skip_blanks = [&] {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  };
  for (skip_blanks(); i < s.size(); skip_blanks()) {
    const std::size_t start = i;
    while (i < s.size() && s[i] != '=' && s[i] != ' ' && s[i] != '\t') ++i;
    KeyValue kv{s.substr(start, i - start), {}};
    skip_blanks();
    if (i < s.size() && s[i] == '=') {
      ++i;
      skip_blanks();
      if (kv.key.empty()) in.fail("comment line: '=' without a key before it");
      if (i < s.size() && s[i] == '"') {
        const std::size_t close = s.find('"', i + 1);
        if (close == std::string_view::npos) {
          in.fail(fmt::format("comment line: value of {} has no closing '\"'", kv.key));
        }
        kv.value = s.substr(i + 1, close - i - 1);
        i = close + 1;
      } else {
        const std::size_t begin = i;
        while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
        kv.value = s.substr(begin, i - begin);
      }
    }
    pairs.push_back(kv);
  }
  return pairs;
}

// Where each quantity molten reads sits in a particle line; -1 when absent.
struct Layout {
  int id = -1, pos = -1, velo = -1, psi = -1;
  int fields = 0;
};

Layout parse_properties(const LineReader& in, std::string_view spec) {
  constexpr int kMaxFields = 1 << 12;  // far beyond any real file; keeps counts from overflowing
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t colon = spec.find(':', start);
    parts.push_back(spec.substr(start, colon == std::string_view::npos ? std::string_view::npos : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  if (parts.size() % 3 != 0) in.fail(fmt::format("Properties={} is not a list of name:type:count", quoted(spec)));
  Layout layout;
  std::vector<std::string_view> seen;
  for (std::size_t p = 0; p < parts.size(); p += 3) {
    const std::string_view name = parts[p], type = parts[p + 1];
    if (type != "R" && type != "I" && type != "S" && type != "L") {
      in.fail(fmt::format("Properties: column {} has type {}; expected R, I, S or L", quoted(name), quoted(type)));
    }
    const std::int64_t count = in.integer(parts[p + 2], fmt::format("the width of column {}", quoted(name)));
    if (count < 1 || count > kMaxFields - layout.fields) {
      in.fail(fmt::format("Properties: column {} has width {}", quoted(name), count));
    }
    for (std::string_view other : seen) {
      if (other == name) in.fail(fmt::format("Properties: column {} appears twice", quoted(name)));
    }
    seen.push_back(name);
    const auto claim = [&](int& slot, std::string_view want_type, std::int64_t want_count) {
      if (type != want_type || count != want_count) {
        in.fail(fmt::format("Properties: column {} must be {}:{}:{}", name, name, want_type, want_count));
      }
      slot = layout.fields;
    };
    if (name == "id") claim(layout.id, "I", 1);
    if (name == "pos") claim(layout.pos, "R", 3);
    if (name == "velo") claim(layout.velo, "R", 3);
    if (name == "psi") claim(layout.psi, "R", 1);
    layout.fields += static_cast<int>(count);
  }
  if (layout.pos < 0) in.fail("Properties has no pos:R:3 column");
  return layout;
}

std::array<double, 3> three_reals(const LineReader& in, std::string_view key, std::string_view value) {
  std::vector<std::string_view> fields;
  split_fields(value, fields);
  if (fields.size() != 3) in.fail(fmt::format("{} needs 3 numbers, found {}", key, fields.size()));
  return {in.real(fields[0], key), in.real(fields[1], key), in.real(fields[2], key)};
}

std::array<bool, 3> parse_pbc(const LineReader& in, std::string_view value) {
  std::vector<std::string_view> fields;
  split_fields(value, fields);
  if (fields.size() != 3) in.fail(fmt::format("pbc needs 3 flags such as \"T T F\", found {}", quoted(value)));
  std::array<bool, 3> pbc{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (same_key(fields[a], "T") || same_key(fields[a], "True")) {
      pbc[a] = true;
    } else if (!same_key(fields[a], "F") && !same_key(fields[a], "False")) {
      in.fail(fmt::format("pbc flag {} is not T or F", quoted(fields[a])));
    }
  }
  return pbc;
}

Box parse_box(const LineReader& in, std::string_view lattice, std::string_view origin, std::array<bool, 3> pbc) {
  std::vector<std::string_view> fields;
  split_fields(lattice, fields);
  if (fields.size() != 9) in.fail(fmt::format("Lattice needs 9 numbers, found {}", fields.size()));
  Vec3 lengths;
  for (std::size_t k = 0; k < 9; ++k) {
    const double v = in.real(fields[k], "Lattice");
    if (k % 4 == 0) {
      if (!(v > 0.0)) in.fail(fmt::format("Lattice: box length {} is not positive", v));
      lengths[static_cast<Eigen::Index>(k / 4)] = v;
    } else if (v != 0.0) {
      in.fail("Lattice has off-diagonal entries; molten's boxes are orthorhombic");
    }
  }
  Vec3 lo = Vec3::Zero();
  if (!origin.empty()) {
    const auto o = three_reals(in, "Origin", origin);
    lo = {o[0], o[1], o[2]};
  }
  const Vec3 hi = lo + lengths;
  // A huge Origin can swallow a small length or overflow it.
  if (!hi.allFinite() || (hi.array() <= lo.array()).any()) in.fail("Origin + Lattice does not give a box with lo < hi");
  return Box(lo, hi, pbc);
}

}  // namespace

void write_xyz(const std::filesystem::path& path, const FrameView& frame) {
  write_atomically(path, [&frame](std::ostream& out) {
    const ParticleStore& s = frame.store;
    const Box& box = frame.box;
    const Vec3 L = box.lengths();
    const auto flag = [&box](int a) { return box.periodic(a) ? 'T' : 'F'; };
    const bool bonds = frame.bond_fraction.size() == s.size() && !s.empty();
    fmt::memory_buffer buf;
    fmt::format_to(fmt::appender(buf), "{}\n", s.size());
    fmt::format_to(fmt::appender(buf),
                   "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Origin=\"{} {} {}\" Properties={} pbc=\"{} {} {}\" "
                   "Time={} Step={}\n",
                   L[0], L[1], L[2], box.lo()[0], box.lo()[1], box.lo()[2],
                   bonds ? std::string(kProperties) + ":bonds:R:1" : std::string(kProperties), flag(0), flag(1),
                   flag(2), frame.time, frame.step);
    for (std::size_t i = 0; i < s.size(); ++i) {
      fmt::format_to(fmt::appender(buf), "{} {} {} {} {} {} {} {} {}", s.id[i], s.x[i], s.y[i], s.z[i], s.vx[i],
                     s.vy[i], s.vz[i], s.psi[i], frame.temperature(i));
      if (bonds) fmt::format_to(fmt::appender(buf), " {}", frame.bond_fraction[i]);
      buf.push_back('\n');
      if (buf.size() > kFlushBytes) {
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

XyzFrame read_xyz(const std::filesystem::path& path) {
  LineReader in(path);
  std::vector<std::string_view> fields;
  if (!in.next()) in.fail_at(1, "empty file; expected the particle count on line 1");
  split_fields(in.line(), fields);
  if (fields.size() != 1) in.fail("expected the particle count alone on line 1");
  const std::int64_t count = in.integer(fields[0], "the particle count");
  if (count < 0) in.fail(fmt::format("negative particle count {}", count));

  if (!in.next()) in.fail("the file ends before the comment line");
  std::string_view lattice, origin, properties, time, step, pbc_flags;
  for (const KeyValue& kv : parse_comment(in)) {
    if (same_key(kv.key, "Lattice")) lattice = kv.value;
    if (same_key(kv.key, "Origin")) origin = kv.value;
    if (same_key(kv.key, "Properties")) properties = kv.value;
    if (same_key(kv.key, "Time")) time = kv.value;
    if (same_key(kv.key, "Step")) step = kv.value;
    if (same_key(kv.key, "pbc")) pbc_flags = kv.value;
  }
  if (lattice.empty()) in.fail("comment line has no Lattice=\"...\"; molten needs the box");
  if (properties.empty()) in.fail("comment line has no Properties=...; molten needs the column layout");
  XyzFrame frame;
  const std::array<bool, 3> pbc = pbc_flags.empty() ? std::array<bool, 3>{true, true, true} : parse_pbc(in, pbc_flags);
  frame.box = parse_box(in, lattice, origin, pbc);
  if (!time.empty()) frame.time = in.real(time, "Time");
  if (!step.empty()) frame.step = static_cast<long>(in.integer(step, "Step"));
  const Layout layout = parse_properties(in, properties);
  // The comment line's text is gone once the next line is read.
  const std::string columns(properties);

  // Every field takes at least one character and one separator.
  const auto n = static_cast<std::uint64_t>(count);
  if (n > in.file_size() / (2 * static_cast<std::uint64_t>(layout.fields))) {
    in.fail_at(1, fmt::format("the file claims {} particles but holds only {} bytes", n, in.file_size()));
  }
  ParticleStore& s = frame.store;
  s.resize(n);
  std::unordered_map<ParticleId, std::size_t> line_of_id;
  if (layout.id >= 0) line_of_id.reserve(n);
  const auto real = [&](int column, int offset, std::string_view what) {
    return in.real(fields[static_cast<std::size_t>(column + offset)], what);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!in.next()) in.fail(fmt::format("the file ends after {} of the {} particles line 1 declares", i, n));
    split_fields(in.line(), fields);
    if (fields.size() != static_cast<std::size_t>(layout.fields)) {
      in.fail(fmt::format("expected {} fields ({}), found {}", layout.fields, columns, fields.size()));
    }
    if (layout.id >= 0) {
      const ParticleId pid = in.integer(fields[static_cast<std::size_t>(layout.id)], "id");
      if (pid < 0) in.fail(fmt::format("negative id {}", pid));
      // The store hands out id max + 1 next, which must stay representable.
      if (pid == std::numeric_limits<ParticleId>::max()) in.fail(fmt::format("id {} is too large", pid));
      const auto [it, fresh] = line_of_id.emplace(pid, in.number());
      if (!fresh) in.fail(fmt::format("id {} appears twice (first on line {})", pid, it->second));
      s.id[i] = pid;
    }
    s.x[i] = real(layout.pos, 0, "pos x");
    s.y[i] = real(layout.pos, 1, "pos y");
    s.z[i] = real(layout.pos, 2, "pos z");
    if (layout.velo >= 0) {
      s.vx[i] = real(layout.velo, 0, "velo x");
      s.vy[i] = real(layout.velo, 1, "velo y");
      s.vz[i] = real(layout.velo, 2, "velo z");
    }
    if (layout.psi >= 0) s.psi[i] = real(layout.psi, 0, "psi");
  }
  while (in.next()) {
    split_fields(in.line(), fields);
    if (!fields.empty()) {
      in.fail(fmt::format("line 1 declares {} particles but more lines follow (one frame per file)", n));
    }
  }
  frame.store.sync_next_id();
  return frame;
}

}  // namespace molten::io
