#pragma once
// A CSV table of numbers that grows one row at a time: energies, sum psi,
// temperatures per step, to plot while a run goes on.
//
//   step,time,kinetic,potential
//   0,0,12.5,-340.25
//   10,0.05,12.625,-340.375
//
// Unlike the other writers this one cannot go through write_atomically: the
// file is open for the whole run and grows row by row. Instead each row is
// formatted in memory, written with one call and flushed to the operating
// system at once, so a crash of the program loses at most the row being
// written (a power loss may lose what the system had not yet put on disk).
// A reader may see the last line half written while the run is going.
//
// Values are written in the shortest form that reads back to the same double
// ("nan" and "inf" for non-finite values, as pandas and numpy read them).

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace molten::io {

class CsvTable {
 public:
  // Creates (or truncates) the file and writes the header line. Throws
  // FileError naming the path when it cannot be opened or written, and
  // std::invalid_argument for no columns or a name holding ',', '"' or a line break.
  CsvTable(std::filesystem::path path, std::vector<std::string> columns);

  // Writes one row and flushes it. Throws std::invalid_argument when the row's
  // length is not the column count, FileError when writing fails.
  void append(std::span<const double> row);
  void append(std::initializer_list<double> row) { append(std::span<const double>(row.begin(), row.size())); }

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  [[nodiscard]] std::size_t rows() const { return rows_; }

 private:
  void write_line(const std::string& line);

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
  std::size_t rows_ = 0;
};

}  // namespace molten::io
