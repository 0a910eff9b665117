// A CSV read by its columns' names in constant memory: what `plot` and `replay` read. Apart
// from the drawing, so that a command reading a CSV does not pull OpenCV into mmprint.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mmprint/core/line_reader.hpp"

namespace mmprint {

// A CSV's columns by their header names, row by row through the project's constant-memory line
// reader: extra columns and any order are fine, a missing one is an error naming it.
class CsvColumns {
 public:
  // `names`: the columns wanted, in the order next() fills them; `written_by` completes the
  // message on missing columns ("is this ... ?").
  CsvColumns(const std::string& path, std::span<const std::string_view> names,
             std::string_view written_by);

  // The next data row into `row` (one value per name); false at the end. Blank lines are
  // skipped. Throws InputError naming the line, the column and a cell that is not a number,
  // or a row with fewer fields than the header.
  bool next(std::span<double> row);

  std::uint64_t line() const { return line_; }
  std::uint64_t bytes_read() const { return reader_.bytes_read(); }
  std::optional<std::uint64_t> size() const { return reader_.size(); }
  const std::string& path() const { return path_; }

  // Whether the header of the CSV at `path` names `column`; false for a file that cannot be
  // read (opening it again for real says why).
  static bool has_column(const std::string& path, std::string_view column);

 private:
  double number(std::string_view cell, std::uint64_t line, std::size_t offset, int col) const;

  std::string path_;
  std::vector<std::string> names_;
  LineReader reader_;
  std::vector<int> column_of_field_;  // per header field: the wanted column it holds, or -1
  std::uint64_t line_ = 0;
};

}  // namespace mmprint
