#include "io/lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/parse_error.hpp"

namespace molten::io {
namespace {

// Output is built in memory and handed to the stream in blocks of about this size.
constexpr std::size_t kFlushBytes = 1 << 16;
// The shortest lines a section can hold: "1 1 0 0 0\n" and "1 1\n".
constexpr std::uint64_t kMinAtomLine = 10, kMinMassLine = 4;

// Header counts LAMMPS writes for other atom styles; harmless when zero.
constexpr std::string_view kZeroOnlyCounts[] = {
    "bonds",          "angles",         "dihedrals",           "impropers",
    "bond types",     "angle types",    "dihedral types",      "improper types",
    "ellipsoids",     "lines",          "triangles",           "bodies",
    "extra bond per atom",     "extra angle per atom",  "extra dihedral per atom",
    "extra improper per atom", "extra special per atom"};
// Sections that carry nothing molten uses: force-field coefficients belong to the
// scene, type labels to LAMMPS' input scripts.
constexpr std::string_view kSkippedSections[] = {"Pair Coeffs", "PairIJ Coeffs", "Atom Type Labels"};

template <class... Args>
void put(fmt::memory_buffer& buf, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(fmt::appender(buf), format, std::forward<Args>(args)...);
}

// The part of a line before '#'; `hint` receives the trimmed rest ("atomic" in "Atoms # atomic").
std::string_view strip_comment(std::string_view line, std::string_view& hint) {
  const std::size_t hash = line.find('#');
  hint = {};
  if (hash == std::string_view::npos) return line;
  hint = line.substr(hash + 1);
  while (!hint.empty() && (hint.front() == ' ' || hint.front() == '\t')) hint.remove_prefix(1);
  while (!hint.empty() && (hint.back() == ' ' || hint.back() == '\t')) hint.remove_suffix(1);
  return line.substr(0, hash);
}

// Data and header values start like numbers; section keywords start with a letter.
bool numeric(std::string_view field) {
  const char c = field.front();
  return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
}

std::string join(const std::vector<std::string_view>& fields, std::size_t from) {
  std::string out;
  for (std::size_t k = from; k < fields.size(); ++k) out.append(k > from ? " " : "").append(fields[k]);
  return out;
}

struct Header {
  std::int64_t atoms = -1, types = -1;
  std::size_t atoms_line = 0, types_line = 0;
  Vec3 lo = Vec3::Constant(-0.5), hi = Vec3::Constant(0.5);  // LAMMPS' defaults
};

void parse_header_line(const LineReader& in, const std::vector<std::string_view>& f, Header& h) {
  std::size_t k = 0;
  while (k < f.size() && numeric(f[k])) ++k;
  const std::string keyword = join(f, k);
  if (keyword.empty()) in.fail("a data line before any section keyword (Masses, Atoms, ...)");
  const auto want = [&](std::size_t values) {
    if (k != values) in.fail(fmt::format("header line '{}' needs {} value(s), found {}", keyword, values, k));
  };
  const auto count = [&]() {
    want(1);
    const std::int64_t c = in.integer(f[0], keyword);
    if (c < 0) in.fail(fmt::format("negative count {} for {}", c, keyword));
    return c;
  };
  const std::string_view bounds[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  for (int a = 0; a < 3; ++a) {
    if (keyword != bounds[a]) continue;
    want(2);
    h.lo[a] = in.real(f[0], keyword);
    h.hi[a] = in.real(f[1], keyword);
    if (!(h.hi[a] > h.lo[a])) in.fail(fmt::format("{}: lo {} is not below hi {}", keyword, h.lo[a], h.hi[a]));
    return;
  }
  if (keyword == "atoms") {
    h.atoms = count(), h.atoms_line = in.number();
  } else if (keyword == "atom types") {
    h.types = count(), h.types_line = in.number();
  } else if (keyword == "xy xz yz") {
    want(3);
    for (std::size_t t = 0; t < 3; ++t) {
      if (in.real(f[t], keyword) != 0.0) in.fail("a triclinic box (nonzero xy xz yz); molten's boxes are orthorhombic");
    }
  } else if (std::find(std::begin(kZeroOnlyCounts), std::end(kZeroOnlyCounts), keyword) != std::end(kZeroOnlyCounts)) {
    if (count() != 0) in.fail(fmt::format("'{}' is not zero; molten reads atom_style atomic", keyword));
  } else {
    in.fail(fmt::format("unknown header line '{}'", keyword));
  }
}

// The sections after the header, read in any order. Atoms and masses go into
// the result as they come; velocities wait until every atom's id is known.
class SectionReader {
 public:
  SectionReader(const LineReader& in, const Header& h)
      : in_(in), natoms_(static_cast<std::uint64_t>(h.atoms)),
        ntypes_(static_cast<std::uint64_t>(std::max<std::int64_t>(h.types, 0))), mass_line_(ntypes_, 0) {
    data_.type_masses.assign(ntypes_, 0.0);
  }

  // The number of data lines the section must hold.
  [[nodiscard]] std::uint64_t expected_rows(std::string_view section) const {
    return section == "Masses" ? ntypes_ : natoms_;
  }

  void start_atoms() {
    data_.store.resize(natoms_);
    type_of_.resize(natoms_);
    atom_of_id_.reserve(natoms_);
  }

  void mass_row(const std::vector<std::string_view>& f) {
    if (f.size() != 2) in_.fail(fmt::format("a Masses line is 'type mass'; found {} fields", f.size()));
    const std::size_t slot = type_index(f[0]);
    if (mass_line_[slot] != 0) {
      in_.fail(fmt::format("a second mass for type {} (first on line {})", slot + 1, mass_line_[slot]));
    }
    const double m = in_.real(f[1], "mass");
    if (!(m > 0.0)) in_.fail(fmt::format("mass {} of type {} is not positive", m, slot + 1));
    data_.type_masses[slot] = m;
    mass_line_[slot] = in_.number();
  }

  void atom_row(const std::vector<std::string_view>& f, std::size_t row) {
    if (f.size() != 5 && f.size() != 8) {
      in_.fail(fmt::format("an atomic Atoms line is 'id type x y z [ix iy iz]'; found {} fields", f.size()));
    }
    const std::int64_t id = in_.integer(f[0], "atom id");
    if (id < 1) in_.fail(fmt::format("atom id {} is not positive", id));
    const auto [it, fresh] = atom_of_id_.emplace(id, AtomEntry{row, in_.number()});
    if (!fresh) in_.fail(fmt::format("atom id {} appears twice (first on line {})", id, it->second.line));
    ParticleStore& s = data_.store;
    s.id[row] = id - 1;
    type_of_[row] = type_index(f[1]);
    s.x[row] = in_.real(f[2], "x");
    s.y[row] = in_.real(f[3], "y");
    s.z[row] = in_.real(f[4], "z");
    for (std::size_t k = 5; k < f.size(); ++k) (void)in_.integer(f[k], "an image flag");
  }

  void velocity_row(const std::vector<std::string_view>& f) {
    if (f.size() != 4) in_.fail(fmt::format("a Velocities line is 'id vx vy vz'; found {} fields", f.size()));
    velocities_.push_back({in_.integer(f[0], "atom id"),
                           {in_.real(f[1], "vx"), in_.real(f[2], "vy"), in_.real(f[3], "vz")},
                           in_.number()});
  }

  // Masses onto atoms, velocities onto ids; `masses_line` is where the Masses
  // section began, 0 when there is none (allowed only without atoms).
  LammpsData finish(std::size_t masses_line, const Box& box) {
    if (masses_line == 0) data_.type_masses.clear();
    for (std::size_t t = 0; masses_line != 0 && t < mass_line_.size(); ++t) {
      if (mass_line_[t] == 0) {
        in_.fail_at(masses_line, fmt::format("the Masses section gives no mass for type {}", t + 1));
      }
    }
    ParticleStore& s = data_.store;
    for (std::size_t i = 0; i < s.size(); ++i) s.mass[i] = data_.type_masses[type_of_[i]];
    std::vector<bool> has_velocity(s.size(), false);
    for (const VelocityRow& row : velocities_) {
      const auto it = atom_of_id_.find(row.id);
      if (it == atom_of_id_.end()) {
        in_.fail_at(row.line, fmt::format("Velocities: atom id {} is not in the Atoms section", row.id));
      }
      const std::size_t i = it->second.index;
      if (has_velocity[i]) {
        in_.fail_at(row.line, fmt::format("Velocities: a second velocity for atom id {}", row.id));
      }
      has_velocity[i] = true;
      s.vx[i] = row.v[0], s.vy[i] = row.v[1], s.vz[i] = row.v[2];
    }
    data_.box = box;
    data_.store.sync_next_id();
    return std::move(data_);
  }

 private:
  struct AtomEntry {
    std::size_t index;
    std::size_t line;
  };
  struct VelocityRow {
    std::int64_t id;
    Vec3 v;
    std::size_t line;
  };

  // 0-based index of a 1-based LAMMPS atom type.
  std::size_t type_index(std::string_view field) const {
    const std::int64_t t = in_.integer(field, "atom type");
    if (t < 1 || static_cast<std::uint64_t>(t) > ntypes_) {
      in_.fail(fmt::format("atom type {} is not in 1..{}", t, ntypes_));
    }
    return static_cast<std::size_t>(t - 1);
  }

  const LineReader& in_;
  std::uint64_t natoms_, ntypes_;
  LammpsData data_;
  std::vector<std::size_t> type_of_;
  std::vector<std::size_t> mass_line_;  // line of each type's mass; 0 until seen
  std::unordered_map<std::int64_t, AtomEntry> atom_of_id_;
  std::vector<VelocityRow> velocities_;
};

}  // namespace

void write_lammps_data(const std::filesystem::path& path, const FrameView& frame) {
  const ParticleStore& s = frame.store;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.mass[i] > 0.0) || !std::isfinite(s.mass[i])) {
      throw std::invalid_argument(
          fmt::format("lammps data: particle id {} has mass {}; LAMMPS needs positive masses", s.id[i], s.mass[i]));
    }
  }
  // One type per distinct mass, ascending; an empty store still gets the one type LAMMPS expects.
  std::vector<double> masses(s.mass.begin(), s.mass.end());
  std::sort(masses.begin(), masses.end());
  masses.erase(std::unique(masses.begin(), masses.end()), masses.end());
  if (masses.empty()) masses.push_back(1.0);
  // LAMMPS keeps an atom only where lo <= x < hi, also along a non-periodic axis.
  Vec3 lo = frame.box.lo(), hi = frame.box.hi();
  const AlignedBuffer<double>* coords[] = {&s.x, &s.y, &s.z};
  for (int a = 0; a < 3; ++a) {
    if (frame.box.periodic(a)) continue;
    for (double c : *coords[a]) {
      lo[a] = std::min(lo[a], c);
      if (c >= hi[a]) hi[a] = std::nextafter(c, HUGE_VAL);
    }
  }
  write_atomically(path, [&](std::ostream& out) {
    fmt::memory_buffer buf;
    const auto flush_if_full = [&] {
      if (buf.size() < kFlushBytes) return;
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    };
    put(buf, "LAMMPS data file written by molten, step {}, time {}, atom_style atomic\n\n", frame.step, frame.time);
    put(buf, "{} atoms\n{} atom types\n\n", s.size(), masses.size());
    put(buf, "{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n", lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    put(buf, "\nMasses\n\n");
    for (std::size_t t = 0; t < masses.size(); ++t) put(buf, "{} {}\n", t + 1, masses[t]);
    put(buf, "\nAtoms # atomic\n\n");
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto type = std::lower_bound(masses.begin(), masses.end(), s.mass[i]) - masses.begin() + 1;
      put(buf, "{} {} {} {} {}\n", s.id[i] + 1, type, s.x[i], s.y[i], s.z[i]);
      flush_if_full();
    }
    put(buf, "\nVelocities\n\n");
    for (std::size_t i = 0; i < s.size(); ++i) {
      put(buf, "{} {} {} {}\n", s.id[i] + 1, s.vx[i], s.vy[i], s.vz[i]);
      flush_if_full();
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

LammpsData read_lammps_data(const std::filesystem::path& path, std::array<bool, 3> periodic) {
  LineReader in(path);
  if (!in.next()) in.fail_at(1, "empty file; a LAMMPS data file starts with a title line");
  std::vector<std::string_view> f;
  std::string_view hint;
  // A non-blank line that does not start like a number names the next section.
  std::string section, section_hint;
  const auto next_data_line = [&]() {
    while (in.next()) {
      split_fields(strip_comment(in.line(), hint), f);
      if (f.empty()) continue;
      if (numeric(f[0])) return true;
      section = join(f, 0), section_hint = hint;
      return false;
    }
    section.clear();
    return false;
  };

  Header h;
  while (next_data_line()) parse_header_line(in, f, h);
  if (h.atoms < 0) in.fail("the header has no 'N atoms' line");
  if (h.atoms > 0 && h.types < 1) in.fail("the header has no 'N atom types' line");
  const auto natoms = static_cast<std::uint64_t>(h.atoms);
  const auto ntypes = static_cast<std::uint64_t>(std::max<std::int64_t>(h.types, 0));
  if (natoms > in.file_size() / kMinAtomLine) {
    in.fail_at(h.atoms_line, fmt::format("the header declares {} atoms but the file holds only {} bytes", natoms,
                                         in.file_size()));
  }
  if (ntypes > in.file_size() / kMinMassLine) {
    in.fail_at(h.types_line, fmt::format("the header declares {} atom types but the file holds only {} bytes",
                                         ntypes, in.file_size()));
  }

  SectionReader reader(in, h);
  std::size_t atoms_line = 0, masses_line = 0, velocities_line = 0;
  while (!section.empty()) {
    const std::string name = section;
    const std::size_t start = in.number();
    const bool skipped =
        std::find(std::begin(kSkippedSections), std::end(kSkippedSections), name) != std::end(kSkippedSections);
    std::size_t* seen = name == "Atoms"        ? &atoms_line
                        : name == "Masses"     ? &masses_line
                        : name == "Velocities" ? &velocities_line
                                               : nullptr;
    if (!seen && !skipped) in.fail(fmt::format("unsupported section '{}'; molten reads atom_style atomic", name));
    if (seen && *seen != 0) in.fail(fmt::format("a second {} section (the first is on line {})", name, *seen));
    if (name == "Atoms" && !section_hint.empty() && section_hint != "atomic") {
      in.fail(fmt::format("the Atoms section is for atom_style '{}'; molten reads atomic", section_hint));
    }
    if (seen) *seen = start;
    if (name == "Atoms") reader.start_atoms();
    const std::uint64_t expected = reader.expected_rows(name);
    std::uint64_t rows = 0;
    while (next_data_line()) {
      if (skipped) continue;
      if (rows == expected) {
        in.fail(fmt::format("the {} section (from line {}) has more lines than the {} declared in the header", name,
                            start, expected));
      }
      if (name == "Masses") reader.mass_row(f);
      if (name == "Atoms") reader.atom_row(f, rows);
      if (name == "Velocities") reader.velocity_row(f);
      ++rows;
    }
    if (!skipped && rows != expected) {
      in.fail(fmt::format("the {} section (from line {}) ends after {} of the {} lines the header declares", name,
                          start, rows, expected));
    }
  }
  if (natoms > 0 && atoms_line == 0) in.fail(fmt::format("no Atoms section; the header declares {} atoms", natoms));
  if (natoms > 0 && masses_line == 0) in.fail("no Masses section; molten needs each atom type's mass");
  return reader.finish(masses_line, Box(h.lo, h.hi, periodic));
}

}  // namespace molten::io
