#include "mmprint/core/csv_columns.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "mmprint/core/error.hpp"

namespace mmprint {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A cell as the user should see it in a message: quoted, and cut if it is long.
std::string quoted(std::string_view cell) {
  if (cell.empty()) return "an empty cell";
  if (cell.size() > 32) return fmt::format("'{}...'", cell.substr(0, 32));
  return fmt::format("'{}'", cell);
}

std::unique_ptr<ByteSource> open_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError({path, 0, 0}, "is a directory, not a CSV file");
  return open_source(path);
}

// The header's field names, a BOM (spreadsheets add one) and quotes removed.
std::vector<std::string_view> header_fields(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::vector<std::string_view> out;
  for (std::size_t pos = 0;;) {
    const std::size_t comma = text.find(',', pos);
    std::string_view name = trim(text.substr(pos, comma == text.npos ? text.npos : comma - pos));
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = name.substr(1, name.size() - 2);
    out.push_back(name);
    if (comma == text.npos) break;
    pos = comma + 1;
  }
  return out;
}

}  // namespace

CsvColumns::CsvColumns(const std::string& path, std::span<const std::string_view> names,
                       std::string_view written_by)
    : path_(path), names_(names.begin(), names.end()), reader_(open_csv(path), path) {
  const std::optional<Line> header = reader_.next();
  if (!header) throw InputError({path_, 0, 0}, "empty file: no header row");
  std::vector<bool> found(names_.size());
  for (const std::string_view name : header_fields(header->text)) {
    int col = -1;
    for (std::size_t c = 0; c < names_.size(); ++c)
      if (!found[c] && name == names_[c]) col = static_cast<int>(c);
    if (col >= 0) found[static_cast<std::size_t>(col)] = true;
    column_of_field_.push_back(col);
  }
  std::string missing;
  int count = 0;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (found[c]) continue;
    missing += fmt::format("{}'{}'", count++ ? ", " : "", names_[c]);
  }
  if (count > 0)
    throw InputError({path_, header->number, 0},
                     fmt::format("missing column{} {} in the header (is this {}?)",
                                 count > 1 ? "s" : "", missing, written_by));
}

bool CsvColumns::next(std::span<double> row) {
  for (;;) {
    const std::optional<Line> line = reader_.next();
    if (!line) return false;
    line_ = line->number;
    const std::string_view text = line->text;
    if (trim(text).empty()) continue;
    std::size_t field = 0;
    for (std::size_t pos = 0;; ++field) {
      const std::size_t comma = text.find(',', pos);
      const std::size_t end = comma == text.npos ? text.size() : comma;
      if (field < column_of_field_.size() && column_of_field_[field] >= 0)
        row[static_cast<std::size_t>(column_of_field_[field])] =
            number(text.substr(pos, end - pos), line->number, pos, column_of_field_[field]);
      if (comma == text.npos) break;
      pos = comma + 1;
    }
    // A short row is usually a file cut off while it was written: say so, do not guess.
    if (field + 1 != column_of_field_.size())
      throw InputError({path_, line->number, 0}, fmt::format("{} fields where the header has {}",
                                                             field + 1, column_of_field_.size()));
    return true;
  }
}

double CsvColumns::number(std::string_view cell, std::uint64_t line, std::size_t offset,
                          int col) const {
  const std::size_t lead = std::min(cell.find_first_not_of(" \t"), cell.size());
  cell = trim(cell);
  std::string_view digits = cell;
  if (digits.starts_with('+')) digits.remove_prefix(1);  // from_chars refuses a plus sign
  double v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc() && end == digits.data() + digits.size() && std::isfinite(v) &&
      !digits.empty())
    return v;
  const bool numeric = ec == std::errc::result_out_of_range ||
                       (ec == std::errc() && end == digits.data() + digits.size());
  throw InputError(
      {path_, line, static_cast<std::uint32_t>(offset + lead + 1)},
      fmt::format("column '{}': {} is not a {}number", names_[static_cast<std::size_t>(col)],
                  quoted(cell), numeric && !digits.empty() ? "finite " : ""));
}

bool CsvColumns::has_column(const std::string& path, std::string_view column) {
  try {
    LineReader reader(open_csv(path), path);
    const std::optional<Line> header = reader.next();
    if (!header) return false;
    const std::vector<std::string_view> fields = header_fields(header->text);
    return std::find(fields.begin(), fields.end(), column) != fields.end();
  } catch (const Error&) {
    return false;
  }
}

}  // namespace mmprint
