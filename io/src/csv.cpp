#include "v2vlp/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace v2vlp::io {

namespace {
std::string describe(const std::string& source, std::size_t line, const std::string& field,
                     const std::string& reason) {
  std::string s = source + ":" + std::to_string(line) + ": ";
  if (!field.empty()) s += "field '" + field + "': ";
  return s + reason;
}

std::string_view trim(std::string_view s) {
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}
}  // namespace

CsvError::CsvError(std::string source, std::size_t line, std::string field, std::string reason)
    : std::runtime_error(describe(source, line, field, reason)),
      source_(std::move(source)), field_(std::move(field)), reason_(std::move(reason)), line_(line) {}

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> fields;
  std::string current;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          current += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        current += c;
      }
    } else if (c == '"' && trim(current).empty()) {
      quoted = was_quoted = true;
      current.clear();
    } else if (c == ',') {
      fields.emplace_back(was_quoted ? current : std::string(trim(current)));
      current.clear();
      was_quoted = false;
    } else if (was_quoted && (c == ' ' || c == '\t' || c == '\r' || c == '\n')) {
      // Blanks after a closing quote (e.g. the '\r' of a CRLF line) are not part of the field.
    } else {
      current += c;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quoted field");
  fields.emplace_back(was_quoted ? current : std::string(trim(current)));
  return fields;
}

std::optional<double> parse_double(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  // strtod accepts what from_chars does plus a leading '+'; it needs a terminated string.
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;  // "+-5" is not a number
  }
  if (text.empty()) return std::nullopt;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

CsvReader::CsvReader(std::istream& in, std::string source_name) : in_(in), source_(std::move(source_name)) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw CsvError(source_, line_, "", "no header row (empty input)");
  if (line_ == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
  try {
    header_ = split_csv_line(line);
  } catch (const std::invalid_argument& e) {
    throw CsvError(source_, line_, "", std::string("malformed header: ") + e.what());
  }
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) throw CsvError(source_, line_, "", "empty column name in header at position " + std::to_string(i + 1));
    for (std::size_t j = 0; j < i; ++j)
      if (header_[j] == header_[i]) throw CsvError(source_, line_, header_[i], "duplicate column in header");
  }
}

std::optional<std::size_t> CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvReader::require_column(std::string_view name) const {
  if (auto c = column(name)) return *c;
  throw CsvError(source_, 1, std::string(name), "required column missing from header");
}

bool CsvReader::next(CsvRow& row) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (trim(line).empty()) continue;
    row.line = line_;
    try {
      row.fields = split_csv_line(line);
    } catch (const std::invalid_argument& e) {
      row.fields.clear();
      throw CsvError(source_, line_, "", e.what());
    }
    return true;
  }
  return false;
}

std::string_view CsvReader::text(const CsvRow& row, std::size_t column) const {
  return column < row.fields.size() ? std::string_view(row.fields[column]) : std::string_view();
}

void CsvReader::fail(const CsvRow& row, std::size_t column, const std::string& reason) const {
  throw CsvError(source_, row.line, column < header_.size() ? header_[column] : std::string("?"), reason);
}

double CsvReader::finite(const CsvRow& row, std::size_t column) const {
  const auto t = text(row, column);
  if (t.empty()) fail(row, column, column < row.fields.size() ? "empty" : "missing (row has too few fields)");
  const auto v = parse_double(t);
  if (!v) fail(row, column, "not a number: '" + std::string(t) + "'");
  if (!std::isfinite(*v)) fail(row, column, "not finite: '" + std::string(t) + "'");
  return *v;
}

std::optional<double> CsvReader::optional_finite(const CsvRow& row, std::optional<std::size_t> column) const {
  if (!column || empty(row, *column)) return std::nullopt;
  return finite(row, *column);
}

long long CsvReader::integer(const CsvRow& row, std::size_t column, long long lo, long long hi) const {
  const auto t = text(row, column);
  if (t.empty()) fail(row, column, "empty");
  const auto v = parse_integer(t);
  if (!v) fail(row, column, "not an integer: '" + std::string(t) + "'");
  if (*v < lo || *v > hi)
    fail(row, column, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]: " + std::string(t));
  return *v;
}

std::string format_double(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, ptr) : std::to_string(value);
}

}  // namespace v2vlp::io
