#pragma once
// Numeric CSV tables with named columns: the exchange format between knudsen's commands and the
// user's own data. Lines starting with '#' are comments; blank lines are skipped; the first other
// line is the header. Every entry must be a finite number: errors name the file, line and column.

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace knudsen {

class Table {
 public:
  Table() = default;
  explicit Table(std::vector<std::string> column_names, std::string source = "table");

  std::size_t rows() const { return rows_; }
  std::size_t columns() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }
  const std::string& source() const { return source_; }

  bool has(std::string_view name) const;
  std::size_t index(std::string_view name) const;  // InputError naming the file if absent
  const std::vector<double>& column(std::string_view name) const;
  const std::vector<double>& column(std::size_t index) const { return data_[index]; }

  // Append a column (all rows) or a row (all columns).
  void add_column(std::string name, std::vector<double> values);
  void add_row(const std::vector<double>& values, std::size_t source_line = 0);

  // "profile.csv:12" for row i, as read from the file (or "table, row 12" when built in memory).
  std::string where(std::size_t row) const;
  // "profile.csv:12: column 'nu'" — the start of an error message about one entry.
  std::string where(std::size_t row, std::string_view column_name) const;

  // Comment lines read with the table (without the leading '#'), and written back by write_csv.
  std::vector<std::string> comments;

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> data_;  // column-major
  std::vector<std::size_t> lines_;         // source line of each row (0: built in memory)
  std::size_t rows_ = 0;
  std::string source_ = "table";
};

Table parse_csv(std::string_view text, std::string source_name);
Table read_csv(const std::string& path);  // InputError if unreadable or malformed
// Writes comments as "# ..." lines, the header, then rows in the shortest form that reads back
// exactly.
void write_csv(std::ostream& out, const Table& table);

}  // namespace knudsen
