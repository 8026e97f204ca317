#include "knudsen/common/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

Table::Table(std::vector<std::string> column_names, std::string source)
    : names_(std::move(column_names)), data_(names_.size()), source_(std::move(source)) {}

bool Table::has(std::string_view name) const {
  for (const auto& n : names_)
    if (n == name) return true;
  return false;
}

std::size_t Table::index(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  std::string list;
  for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
  throw InputError(
      fmt::format("{}: missing column '{}' (the header has: {})", source_, name, list));
}

const std::vector<double>& Table::column(std::string_view name) const {
  return data_[index(name)];
}

void Table::add_column(std::string name, std::vector<double> values) {
  if (has(name)) throw InputError(fmt::format("{}: duplicate column '{}'", source_, name));
  if (!names_.empty() && values.size() != rows_) {
    throw std::logic_error("Table::add_column: column length differs from the table's rows");
  }
  rows_ = values.size();
  if (lines_.size() != rows_) lines_.assign(rows_, 0);
  names_.push_back(std::move(name));
  data_.push_back(std::move(values));
}

void Table::add_row(const std::vector<double>& values, std::size_t source_line) {
  if (values.size() != names_.size()) {
    throw std::logic_error("Table::add_row: row length differs from the number of columns");
  }
  for (std::size_t c = 0; c < values.size(); ++c) data_[c].push_back(values[c]);
  lines_.push_back(source_line);
  ++rows_;
}

std::string Table::where(std::size_t row) const {
  if (row < lines_.size() && lines_[row] > 0) return fmt::format("{}:{}", source_, lines_[row]);
  return fmt::format("{}, row {}", source_, row + 1);
}

std::string Table::where(std::size_t row, std::string_view column_name) const {
  return fmt::format("{}: column '{}'", where(row), column_name);
}

Table parse_csv(std::string_view text, std::string source_name) {
  Table table;
  std::vector<std::string> comments;
  bool have_header = false;
  std::size_t line_number = 0;
  std::size_t start = 0;
  std::vector<double> row;
  while (start <= text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    if (line.front() == '#') {
      comments.emplace_back(trim(line.substr(1)));
      continue;
    }
    const auto fields = split(line);
    if (!have_header) {
      std::vector<std::string> names;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty()) {
          throw InputError(
              fmt::format("{}:{}: header column {} has no name", source_name, line_number, c + 1));
        }
        for (const auto& earlier : names) {
          if (earlier == fields[c]) {
            throw InputError(fmt::format("{}:{}: duplicate column '{}' in the header", source_name,
                                         line_number, fields[c]));
          }
        }
        names.emplace_back(fields[c]);
      }
      table = Table(std::move(names), source_name);
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns()) {
      throw InputError(fmt::format("{}:{}: {} fields, but the header names {} columns", source_name,
                                   line_number, fields.size(), table.columns()));
    }
    row.assign(fields.size(), 0.0);
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const auto field = fields[c];
      const char* first = field.data();
      const char* last = field.data() + field.size();
      if (!field.empty() && *first == '+') ++first;  // from_chars does not take a leading '+'
      double value = 0.0;
      const auto [ptr, error] = std::from_chars(first, last, value);
      if (field.empty() || error != std::errc() || ptr != last) {
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", source_name,
                                     line_number, table.names()[c], field));
      }
      if (!std::isfinite(value)) {
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a finite number", source_name,
                                     line_number, table.names()[c], field));
      }
      row[c] = value;
    }
    table.add_row(row, line_number);
    if (end == text.size()) break;
  }
  if (!have_header)
    throw InputError(fmt::format("{}: no header line (the file is empty)", source_name));
  table.comments = std::move(comments);
  return table;
}

Table read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open '{}'", path));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("cannot read '{}'", path));
  return parse_csv(buffer.str(), path);
}

void write_csv(std::ostream& out, const Table& table) {
  for (const auto& comment : table.comments) out << "# " << comment << '\n';
  for (std::size_t c = 0; c < table.columns(); ++c) out << (c ? "," : "") << table.names()[c];
  out << '\n';
  std::string line;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    line.clear();
    for (std::size_t c = 0; c < table.columns(); ++c) {
      if (c) line += ',';
      line += fmt::format("{}", table.column(c)[r]);  // shortest round-trip form
    }
    line += '\n';
    out << line;
  }
}

}  // namespace knudsen
