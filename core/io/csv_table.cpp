#include "io/csv_table.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/atomic_file.hpp"

namespace molten::io {

CsvTable::CsvTable(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("csv table " + path_.string() + ": no columns");
  for (const std::string& name : columns_) {
    // Quoting would be legal CSV, but plain names keep every reader (and awk) simple.
    if (name.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument(fmt::format("csv table {}: column name '{}' holds a comma, quote or line break",
                                              path_.string(), name));
    }
  }
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError(fmt::format("cannot open {} for writing: {}", path_.string(), std::strerror(errno)));
  write_line(fmt::format("{}\n", fmt::join(columns_, ",")));
}

void CsvTable::append(std::span<const double> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("csv table {} has {} columns; the row has {} values", path_.string(),
                                            columns_.size(), row.size()));
  }
  write_line(fmt::format("{}\n", fmt::join(row, ",")));
  ++rows_;
}

void CsvTable::write_line(const std::string& line) {
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  out_.flush();
  if (!out_) throw FileError(fmt::format("writing {} failed: {}", path_.string(), std::strerror(errno)));
}

}  // namespace molten::io
