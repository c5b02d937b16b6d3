#pragma once
// CSV with a header row; columns are found by name (order free, unknown columns ignored).
// Errors name the source, the line and the field, so that a user can fix the file.
// Quoting: fields may be wrapped in double quotes ("" inside for a quote); no embedded newlines.

#include <cstddef>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace v2vlp::io {

// An error in one field (or the header) of a CSV source. what() reads
// "<source>:<line>: field '<field>': <reason>" (without the field part when field is empty).
class CsvError : public std::runtime_error {
 public:
  CsvError(std::string source, std::size_t line, std::string field, std::string reason);
  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string source_, field_, reason_;
  std::size_t line_;
};

// Splits one CSV line into fields (RFC 4180 quoting within the line, surrounding blanks trimmed).
// Throws std::invalid_argument on an unterminated quote.
std::vector<std::string> split_csv_line(std::string_view line);

// Strict number parsing of a whole field (surrounding blanks allowed): nullopt when the field is
// empty or not entirely a number. "nan" and "inf" parse (callers decide whether they are allowed).
std::optional<double> parse_double(std::string_view text);
std::optional<long long> parse_integer(std::string_view text);

struct CsvRow {
  std::size_t line = 0;             // 1-based line number in the source
  std::vector<std::string> fields;  // as many as the line had
};

class CsvReader {
 public:
  // Reads the header. Throws CsvError when the source is empty or the header is malformed
  // (empty or duplicate column names).
  CsvReader(std::istream& in, std::string source_name);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::optional<std::size_t> column(std::string_view name) const;
  // Throws CsvError (line 1) naming the missing column.
  std::size_t require_column(std::string_view name) const;

  // Reads the next non-blank line. Returns false at the end of the source. A line whose quoting
  // is malformed throws CsvError; the reader stays usable for the lines after it.
  bool next(CsvRow& row);

  // Field access by column index; throw CsvError naming source, line and the column's name.
  // The field text, or "" when the row is shorter than the header.
  std::string_view text(const CsvRow& row, std::size_t column) const;
  bool empty(const CsvRow& row, std::size_t column) const { return text(row, column).empty(); }
  // A finite number; empty, non-numeric, NaN and inf throw.
  double finite(const CsvRow& row, std::size_t column) const;
  // A finite number, or nullopt when the field is empty or the column is absent.
  std::optional<double> optional_finite(const CsvRow& row, std::optional<std::size_t> column) const;
  // An integer in [lo, hi].
  long long integer(const CsvRow& row, std::size_t column, long long lo, long long hi) const;

  [[noreturn]] void fail(const CsvRow& row, std::size_t column, const std::string& reason) const;

 private:
  std::istream& in_;
  std::string source_;
  std::vector<std::string> header_;
  std::size_t line_ = 0;
};

// Writes one CSV field list; numbers with full round-trip precision.
std::string format_double(double value);

}  // namespace v2vlp::io
