#include "scene/toml_reader.hpp"

#include <cmath>
#include <sstream>

namespace molten::scene {
namespace {

std::string describe(const Range& r) {
  std::ostringstream s;
  s << "a number";
  if (std::isfinite(r.lo) && std::isfinite(r.hi)) {
    s << " in " << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << "]";
  } else if (std::isfinite(r.lo)) {
    s << (r.lo_open ? " > " : " >= ") << r.lo;
  } else if (std::isfinite(r.hi)) {
    s << " <= " << r.hi;
  }
  return s.str();
}

bool inside(double v, const Range& r) {
  return std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

}  // namespace

void Report::error(const toml::source_region& where, const std::string& key, const std::string& message,
                   const std::string& hint) {
  diagnostics_.push_back({file_, static_cast<long>(where.begin.line), static_cast<long>(where.begin.column), key,
                          message, hint});
}

TableReader::TableReader(const toml::table& table, std::string path, Report& report)
    : table_(table), path_(std::move(path)), report_(report) {}

const toml::source_region& TableReader::where(const std::string& key) const {
  if (const toml::node* n = table_.get(key)) return n->source();
  return table_.source();
}

void TableReader::error(const std::string& key, const std::string& message, const std::string& hint) {
  report_.error(where(key), key_path(key), message, hint);
}

const toml::node* TableReader::node(const std::string& key) {
  read_.insert(key);
  return table_.get(key);
}

std::optional<double> TableReader::optional_number(const std::string& key, Range range) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const std::optional<double> v = as_number(*n);
  if (!v) {
    error(key, "expected " + describe(range) + ", found a " + std::string(toml::impl::node_type_friendly_names[static_cast<int>(n->type())]));
    return std::nullopt;
  }
  if (!inside(*v, range)) {
    std::ostringstream s;
    s << "value " << *v << " is out of range";
    error(key, s.str(), "expected " + describe(range));
    return std::nullopt;
  }
  return v;
}

double TableReader::number(const std::string& key, double fallback, Range range) {
  return optional_number(key, range).value_or(fallback);
}

long TableReader::integer(const std::string& key, long fallback, long lo, long hi) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* i = n->as_integer();
  if (i == nullptr) {
    error(key, "expected a whole number", "write it without a decimal point, e.g. " + std::to_string(fallback));
    return fallback;
  }
  if (i->get() < lo || i->get() > hi) {
    error(key, "value " + std::to_string(i->get()) + " is out of range",
          "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return fallback;
  }
  return static_cast<long>(i->get());
}

bool TableReader::boolean(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (const auto* b = n->as_boolean()) return b->get();
  error(key, "expected true or false");
  return fallback;
}

std::string TableReader::text(const std::string& key, const std::string& fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  if (const auto* s = n->as_string()) return s->get();
  error(key, "expected a string in quotes");
  return fallback;
}

std::string TableReader::choice(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& choices) {
  const std::string v = text(key, fallback);
  for (const std::string& c : choices) {
    if (v == c) return v;
  }
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  const std::string near = closest_match(v, choices);
  error(key, "\"" + v + "\" is not one of " + list, near.empty() ? "" : "did you mean \"" + near + "\"?");
  return fallback;
}

std::optional<Vec3> TableReader::optional_vec3(const std::string& key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a != nullptr && a->size() == 3) {
    Vec3 v;
    bool good = true;
    for (int k = 0; k < 3; ++k) {
      const std::optional<double> x = as_number(*a->get(static_cast<std::size_t>(k)));
      good = good && x && std::isfinite(*x);
      v[k] = x.value_or(0.0);
    }
    if (good) return v;
  }
  error(key, "expected three finite numbers, e.g. [0.0, 0.0, 1.0]");
  return std::nullopt;
}

Vec3 TableReader::vec3(const std::string& key, const Vec3& fallback) { return optional_vec3(key).value_or(fallback); }

std::array<int, 3> TableReader::int3(const std::string& key, std::array<int, 3> fallback, int lo, int hi) {
  const toml::node* n = node(key);
  if (n == nullptr) return fallback;
  const auto* a = n->as_array();
  std::array<int, 3> v{};
  bool good = a != nullptr && a->size() == 3;
  for (std::size_t k = 0; good && k < 3; ++k) {
    const auto* i = a->get(k)->as_integer();
    good = i != nullptr && i->get() >= lo && i->get() <= hi;
    if (good) v[k] = static_cast<int>(i->get());
  }
  if (good) return v;
  error(key, "expected three whole numbers in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
        "e.g. [10, 4, 4]");
  return fallback;
}

std::optional<std::vector<std::vector<double>>> TableReader::rows(const std::string& key, std::size_t width) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  std::vector<std::vector<double>> out;
  bool good = a != nullptr && !a->empty();
  for (std::size_t r = 0; good && r < a->size(); ++r) {
    const auto* row = a->get(r)->as_array();
    good = row != nullptr && row->size() == width;
    std::vector<double> values;
    for (std::size_t k = 0; good && k < width; ++k) {
      const std::optional<double> x = as_number(*row->get(k));
      good = x && std::isfinite(*x);
      values.push_back(x.value_or(0.0));
    }
    out.push_back(std::move(values));
  }
  if (good) return out;
  error(key, "expected a list of rows of " + std::to_string(width) + " numbers",
        width == 2 ? "e.g. [[0.0, 1.0], [10.0, 5.0]] as [time, value] pairs" : "e.g. [[0.0, 0, 0, 0], [5.0, 1, 0, 0]]");
  return std::nullopt;
}

std::optional<TableReader> TableReader::table(const std::string& key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* t = n->as_table()) return TableReader(*t, key_path(key), report_);
  error(key, "expected a table, [" + key_path(key) + "]");
  return std::nullopt;
}

std::vector<TableReader> TableReader::tables(const std::string& key) {
  std::vector<TableReader> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  const auto* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    error(key, "expected an array of tables, written [[" + key_path(key) + "]]");
    return out;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    out.emplace_back(*a->get(k)->as_table(), key_path(key) + "[" + std::to_string(k) + "]", report_);
  }
  return out;
}

void TableReader::finish() {
  std::vector<std::string> known(read_.begin(), read_.end());
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (read_.count(key)) continue;
    const std::string near = closest_match(key, known);
    report_.error(k.source(), key_path(key), "unknown key",
                  near.empty() ? "remove it; docs/scene-format.md lists the keys" : "did you mean '" + near + "'?");
  }
}

}  // namespace molten::scene
