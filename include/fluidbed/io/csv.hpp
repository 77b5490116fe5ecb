// Comma-separated tables: a streaming writer with a header row (numbers at full precision,
// text cells quoted per RFC 4180 when needed) and readers for text or numeric tables that
// report the file, line and column of anything malformed.
// Format read: one header row of column names, then rows with exactly as many fields;
// blank lines and lines starting with '#' (comments, e.g. the source of a data file) are
// skipped; fields may be quoted ("a, b" or "say ""hi"""); CR-LF line ends are accepted.
// Numeric cells are parsed with strtod and must be complete ("1.5e3", "nan", "inf" are
// accepted; "", "1.5x" are errors). Tested in tests/unit/io/csv_test.cpp.
#pragma once

#include <fluidbed/core/types.hpp>

#include <Eigen/Core>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed::io {

// A CSV file that cannot be opened, written or parsed; the message names file and line.
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Shortest text that reads back to exactly the same double (%.15g, else %.16g, else %.17g).
inline std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

// A text cell, quoted only when it holds a comma, a quote, a newline or edge spaces.
inline std::string quote_csv_field(const std::string& text) {
  const bool needs = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!needs) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

// Writes rows as they come (a probe file grows during a run); every row is checked
// against the header length. The file is flushed by flush() and closed by the destructor.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, std::vector<std::string> columns)
      : path_(path), columns_(std::move(columns)), out_(path) {
    if (!out_) throw CsvError("cannot open '" + path_ + "' for writing");
    if (columns_.empty()) throw CsvError("CSV '" + path_ + "': a table needs at least one column");
    write_fields(columns_);
  }

  void row(const std::vector<double>& values) {
    check_width(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << format_number(values[i]);
    end_row();
  }
  void row(std::initializer_list<double> values) { row(std::vector<double>(values)); }
  // A row of text cells (numbers already formatted, e.g. with format_number).
  void text_row(const std::vector<std::string>& cells) {
    check_width(cells.size());
    write_fields(cells);
  }
  void flush() {
    out_.flush();
    if (!out_) throw CsvError("write to '" + path_ + "' failed");
  }
  std::size_t rows_written() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  void check_width(std::size_t n) const {
    if (n != columns_.size())
      throw CsvError("CSV '" + path_ + "': row " + std::to_string(rows_ + 1) + " has " + std::to_string(n) +
                     " values, the header has " + std::to_string(columns_.size()) + " columns");
  }
  void write_fields(const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << quote_csv_field(cells[i]);
    end_row();
  }
  void end_row() {
    out_ << '\n';
    if (!out_) throw CsvError("write to '" + path_ + "' failed");
    ++rows_;
  }
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
  std::size_t rows_ = 0;
};

// A table of text cells as read; `line[r]` is the file line of row r (for messages).
struct CsvText {
  std::string source;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> line;

  std::size_t column_index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    throw CsvError("CSV '" + source + "': no column '" + name + "'");
  }
  // The cell at (row, column) as a number; a malformed cell names its line and column.
  double number(std::size_t row, std::size_t column) const {
    const std::string& text = rows.at(row).at(column);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
      throw CsvError("CSV '" + source + "' line " + std::to_string(line.at(row)) + ", column '" + columns[column] +
                     "': '" + text + "' is not a number");
    return value;
  }
};

// Numeric table: values(r, c) is row r of column c.
struct CsvNumeric {
  std::string source;
  std::vector<std::string> columns;
  Eigen::MatrixXd values;

  Eigen::Index column_index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<Eigen::Index>(i);
    throw CsvError("CSV '" + source + "': no column '" + name + "'");
  }
  Eigen::VectorXd column(const std::string& name) const { return values.col(column_index(name)); }
};

namespace detail {

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// Splits one record; `in` may hold further lines when a quoted field spans a line break.
// Unquoted fields are trimmed of spaces and tabs; quoted fields are kept exactly.
inline std::vector<std::string> split_csv_record(std::string record, std::istream& in, std::size_t& line,
                                                 const std::string& source) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, was_quoted = false;
  const std::size_t first_line = line;
  auto finish = [&] {
    fields.push_back(was_quoted ? field : trim(field));
    field.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0;; ++i) {
    if (i == record.size()) {
      if (!quoted) break;
      std::string next;
      if (!std::getline(in, next))
        throw CsvError("CSV '" + source + "' line " + std::to_string(first_line) + ": unterminated quoted field");
      ++line;
      if (!next.empty() && next.back() == '\r') next.pop_back();
      record += '\n' + next;
    }
    const char ch = record[i];
    if (quoted) {
      if (ch != '"') {
        field += ch;
      } else if (i + 1 < record.size() && record[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (ch == ',') {
      finish();
    } else if (ch == '"' && !was_quoted && trim(field).empty()) {
      field.clear();
      quoted = was_quoted = true;
    } else if (was_quoted && ch != ' ' && ch != '\t') {
      throw CsvError("CSV '" + source + "' line " + std::to_string(line) + ": text after a closing quote");
    } else if (!was_quoted) {
      field += ch;
    }
  }
  finish();
  return fields;
}

}  // namespace detail

// Reads any CSV into text cells; `source` names the stream in messages.
inline CsvText read_csv_text(std::istream& in, const std::string& source = "<stream>") {
  CsvText table;
  table.source = source;
  std::string record;
  std::size_t line = 0;
  bool have_header = false;
  while (std::getline(in, record)) {
    ++line;
    if (!record.empty() && record.back() == '\r') record.pop_back();
    const std::string stripped = detail::trim(record);
    if (stripped.empty() || stripped[0] == '#') continue;
    const std::size_t record_line = line;
    std::vector<std::string> fields = detail::split_csv_record(record, in, line, source);
    if (!have_header) {
      for (const auto& name : fields)
        if (name.empty()) throw CsvError("CSV '" + source + "' line " + std::to_string(record_line) + ": empty column name");
      table.columns = std::move(fields);
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns.size())
      throw CsvError("CSV '" + source + "' line " + std::to_string(record_line) + ": " + std::to_string(fields.size()) +
                     " fields, the header has " + std::to_string(table.columns.size()));
    table.rows.push_back(std::move(fields));
    table.line.push_back(record_line);
  }
  if (!have_header) throw CsvError("CSV '" + source + "': no header row (empty file)");
  return table;
}

inline CsvText read_csv_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError("cannot open '" + path + "' for reading");
  return read_csv_text(in, path);
}

inline CsvNumeric to_numeric(const CsvText& text) {
  CsvNumeric table;
  table.source = text.source;
  table.columns = text.columns;
  table.values.resize(static_cast<Eigen::Index>(text.rows.size()), static_cast<Eigen::Index>(text.columns.size()));
  for (std::size_t r = 0; r < text.rows.size(); ++r)
    for (std::size_t c = 0; c < text.columns.size(); ++c)
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = text.number(r, c);
  return table;
}

// Reads a table whose every cell is a number.
inline CsvNumeric read_csv_numeric(const std::string& path) { return to_numeric(read_csv_text(path)); }
inline CsvNumeric read_csv_numeric(std::istream& in, const std::string& source = "<stream>") {
  return to_numeric(read_csv_text(in, source));
}

// Writes a whole numeric table at once.
inline void write_csv(const std::string& path, const std::vector<std::string>& columns, const Eigen::MatrixXd& values) {
  if (values.cols() != static_cast<Eigen::Index>(columns.size()))
    throw CsvError("CSV '" + path + "': " + std::to_string(values.cols()) + " data columns, " +
                   std::to_string(columns.size()) + " names");
  CsvWriter writer(path, columns);
  std::vector<double> row(columns.size());
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) row[static_cast<std::size_t>(c)] = values(r, c);
    writer.row(row);
  }
  writer.flush();
}

}  // namespace fluidbed::io
