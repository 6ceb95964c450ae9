#pragma once
// What every reader throws on bad input, and the line reader they share so that
// each error names the file, the line and what was expected there.
//
// Readers throw FileError (atomic_file.hpp) when a file cannot be opened and
// ParseError when its content is wrong. Messages read "path:line: problem", the
// form editors and compilers use, so a user can jump straight to the line.

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace molten::io {

class ParseError : public std::runtime_error {
 public:
  ParseError(const std::filesystem::path& file, std::size_t line, const std::string& problem)
      : std::runtime_error(fmt::format("{}:{}: {}", file.string(), line, problem)), file_(file), line_(line) {}

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::filesystem::path file_;
  std::size_t line_;
};

// A field as quoted in an error: hostile input may hold megabyte-long "numbers".
inline std::string quoted(std::string_view field) {
  constexpr std::size_t kShown = 40;
  if (field.size() <= kShown) return fmt::format("'{}'", field);
  return fmt::format("'{}...'", field.substr(0, kShown));
}

// Splits on blanks and tabs into `fields` (reused between lines to avoid allocating).
inline void split_fields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
}

// Reads a text file one line at a time and counts lines. Numbers are parsed
// strictly: the whole field must be the number, and reals must be finite.
class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw FileError(fmt::format("cannot open {} for reading: {}", file.string(), std::strerror(errno)));
    std::error_code ec;
    // A folder opens as a stream on Linux and then reads as empty.
    if (std::filesystem::is_directory(file, ec)) {
      throw FileError(fmt::format("cannot read {}: it is a folder", file.string()));
    }
    const std::uintmax_t size = std::filesystem::file_size(file, ec);
    size_ = ec ? 0 : size;
  }

  // Moves to the next line, without its line ending; false at the end of the file.
  bool next() {
    if (!std::getline(in_, line_)) return false;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    ++number_;
    return true;
  }

  [[nodiscard]] std::string_view line() const { return line_; }
  // 1-based number of the current line; 0 before the first.
  [[nodiscard]] std::size_t number() const { return number_; }
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  // Bytes in the file: the ceiling for any count it claims.
  [[nodiscard]] std::uintmax_t file_size() const { return size_; }

  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(file_, number_, problem); }
  [[noreturn]] void fail_at(std::size_t line, const std::string& problem) const {
    throw ParseError(file_, line, problem);
  }

  [[nodiscard]] double real(std::string_view field, std::string_view what) const {
    if (field.size() > 1 && field[0] == '+' && field[1] != '-') field.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    // from_chars reports 1e400 and 1e-400 as out of range; "inf" and "nan" parse but are refused.
    if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
      fail(fmt::format("expected a finite number for {}, found {}", what, quoted(field)));
    }
    return value;
  }

  [[nodiscard]] std::int64_t integer(std::string_view field, std::string_view what) const {
    if (field.size() > 1 && field[0] == '+' && field[1] != '-') field.remove_prefix(1);
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size()) {
      fail(fmt::format("expected an integer for {}, found {}", what, quoted(field)));
    }
    return value;
  }

 private:
  std::filesystem::path file_;
  std::ifstream in_;
  std::string line_;
  std::size_t number_ = 0;
  std::uintmax_t size_ = 0;
};

}  // namespace molten::io
