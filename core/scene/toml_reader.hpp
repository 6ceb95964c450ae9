#pragma once
// Typed, checked access to one TOML table: every read names its key, every
// failure becomes a Diagnostic with file, line and column, and finish()
// reports the keys nobody asked for, with the nearest known key as a hint.

#include <toml++/toml.h>

#include <array>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "box.hpp"
#include "scene/diagnostics.hpp"

namespace molten::scene {

class Report {
 public:
  explicit Report(std::string file) : file_(std::move(file)) {}
  void error(const toml::source_region& where, const std::string& key, const std::string& message,
             const std::string& hint = "");
  [[nodiscard]] bool ok() const { return diagnostics_.empty(); }
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<Diagnostic> diagnostics_;
};

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself excluded
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range unit() { return {0.0, 1.0, false}; }
};

class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, Report& report);

  double number(const std::string& key, double fallback, Range range = {});
  std::optional<double> optional_number(const std::string& key, Range range = {});
  long integer(const std::string& key, long fallback, long lo, long hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  // One of `choices`; the error lists them.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices);
  Vec3 vec3(const std::string& key, const Vec3& fallback);
  std::optional<Vec3> optional_vec3(const std::string& key);
  std::array<int, 3> int3(const std::string& key, std::array<int, 3> fallback, int lo, int hi);
  // Rows of numbers of one width, e.g. [[t, x, y, z], ...].
  std::optional<std::vector<std::vector<double>>> rows(const std::string& key, std::size_t width);
  bool has(const std::string& key) const { return table_.contains(key); }
  // Marks a key as known without reading it (read elsewhere, e.g. as a number or rows).
  const toml::node* node(const std::string& key);

  std::optional<TableReader> table(const std::string& key);
  std::vector<TableReader> tables(const std::string& key);  // an array of tables, [[key]]

  // Reports every key that was never read.
  void finish();
  void error(const std::string& key, const std::string& message, const std::string& hint = "");
  [[nodiscard]] std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[nodiscard]] const toml::source_region& where(const std::string& key) const;

 private:
  const toml::table& table_;
  std::string path_;
  Report& report_;
  std::set<std::string> read_;
};

}  // namespace molten::scene
