// CSV reader: named columns, strict numbers, errors that name source, line and field, and a
// reader that survives bad lines.
#include "v2vlp/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace v2vlp::io {
namespace csv_test {  // the file's own names: test files share unity batches
namespace {

using Fields = std::vector<std::string>;

TEST(SplitCsvLine, SplitsOnCommasAndTrimsBlanksAroundUnquotedFields) {
  EXPECT_EQ(split_csv_line("a,b,c"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(split_csv_line(" a ,\tb\t, c \r"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(split_csv_line(""), (Fields{""}));
  EXPECT_EQ(split_csv_line(",,"), (Fields{"", "", ""}));
  EXPECT_EQ(split_csv_line("a b,c"), (Fields{"a b", "c"}));
}

TEST(SplitCsvLine, KeepsCommasQuotesAndBlanksInsideQuotedFields) {
  EXPECT_EQ(split_csv_line(R"("a,b",c)"), (Fields{"a,b", "c"}));
  EXPECT_EQ(split_csv_line(R"("say ""hi""",x)"), (Fields{R"(say "hi")", "x"}));
  EXPECT_EQ(split_csv_line(R"(" padded ",x)"), (Fields{" padded ", "x"}));
  EXPECT_EQ(split_csv_line(R"(x,"")"), (Fields{"x", ""}));
}

TEST(SplitCsvLine, DropsBlanksOutsideTheQuotesOfAQuotedField) {
  // A CRLF file whose last field is quoted leaves '\r' after the closing quote.
  EXPECT_EQ(split_csv_line("a,\"b\"\r"), (Fields{"a", "b"}));
  EXPECT_EQ(split_csv_line(R"(  "a"  , "b" )"), (Fields{"a", "b"}));
}

TEST(SplitCsvLine, ThrowsOnAnUnterminatedQuote) {
  EXPECT_THROW(split_csv_line(R"(a,"b)"), std::invalid_argument);
  EXPECT_THROW(split_csv_line(R"(")"), std::invalid_argument);
}

TEST(ParseDouble, AcceptsWholeNumbersWithSurroundingBlanks) {
  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_EQ(parse_double(" -2e-3 "), -2e-3);
  EXPECT_EQ(parse_double("+7"), 7.0);
  EXPECT_EQ(parse_double(".5"), 0.5);
  EXPECT_EQ(parse_double("1E3"), 1000.0);
}

TEST(ParseDouble, RejectsEmptyPartialAndNonNumericText) {
  for (const char* bad : {"", "  ", "abc", "1.5x", "1,5", "1 2", "--1", "+-1", "e5", "."})
    EXPECT_FALSE(parse_double(bad).has_value()) << "'" << bad << "'";
}

TEST(ParseDouble, ParsesNanAndInfinityForTheCallerToReject) {
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_TRUE(std::isnan(*parse_double("NaN")));
  EXPECT_EQ(*parse_double("inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(*parse_double("-Infinity"), -std::numeric_limits<double>::infinity());
  // Out of range overflows to infinity, so that finite() rejects it instead of a silent HUGE_VAL.
  EXPECT_EQ(*parse_double("1e999"), std::numeric_limits<double>::infinity());
}

TEST(ParseInteger, AcceptsWholeIntegersOnly) {
  EXPECT_EQ(parse_integer("42"), 42);
  EXPECT_EQ(parse_integer(" -7 "), -7);
  EXPECT_EQ(parse_integer("+3"), 3);
  for (const char* bad : {"", "1.0", "1e3", "0x10", "12a", "+", "+-5", "-+5", "99999999999999999999"})
    EXPECT_FALSE(parse_integer(bad).has_value()) << "'" << bad << "'";
}

TEST(FormatDouble, RoundTripsEveryBitPattern) {
  std::mt19937_64 rng(1234);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const auto back = parse_double(format_double(v));
    ASSERT_TRUE(back.has_value()) << format_double(v);
    ASSERT_EQ(std::memcmp(&*back, &v, sizeof v), 0) << format_double(v);
  }
  for (double v : {0.0, -0.0, 1e-320, std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()}) {
    const auto back = parse_double(format_double(v));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(std::memcmp(&*back, &v, sizeof v), 0) << format_double(v);
  }
  EXPECT_EQ(format_double(0.1), "0.1");  // shortest form, not 0.10000000000000001
  EXPECT_EQ(format_double(std::nan("")), "nan");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvReader, FindsColumnsByNameInAnyOrderAndIgnoresUnknownOnes) {
  std::istringstream in("rss_w, extra ,id\n1.5,zzz,a\n");
  CsvReader r(in, "t.csv");
  EXPECT_EQ(r.header(), (Fields{"rss_w", "extra", "id"}));
  EXPECT_EQ(r.column("id"), 2u);
  EXPECT_EQ(r.column("rss_w"), 0u);
  EXPECT_FALSE(r.column("missing").has_value());
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 2u);
  EXPECT_EQ(r.finite(row, r.require_column("rss_w")), 1.5);
  EXPECT_EQ(r.text(row, 2), "a");
  EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, SkipsBlankLinesAndCountsThemInLineNumbers) {
  std::istringstream in("\n\nx\r\n\n 1 \r\n   \n2");
  CsvReader r(in, "t.csv");
  EXPECT_EQ(r.header(), (Fields{"x"}));
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 5u);
  EXPECT_EQ(r.finite(row, 0), 1.0);
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 7u);
  EXPECT_EQ(r.finite(row, 0), 2.0);
  EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, StripsAUtf8ByteOrderMarkFromTheHeader) {
  std::istringstream in("\xEF\xBB\xBFid,x\n");
  CsvReader r(in, "t.csv");
  EXPECT_EQ(r.column("id"), 0u);
}

TEST(CsvReader, RejectsEmptyInputAndMalformedHeadersNamingTheSource) {
  const auto error_of = [](const std::string& text) -> std::string {
    std::istringstream in(text);
    try {
      CsvReader r(in, "cal.csv");
    } catch (const CsvError& e) {
      EXPECT_EQ(e.source(), "cal.csv");
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("").find("cal.csv:"), std::string::npos);
  EXPECT_NE(error_of("\n  \n").find("empty input"), std::string::npos);
  EXPECT_NE(error_of("a,,b\n").find("empty column name"), std::string::npos);
  EXPECT_NE(error_of("a,b,a\n").find("field 'a': duplicate"), std::string::npos);
  EXPECT_NE(error_of("a,\"b\n").find("malformed header"), std::string::npos);
}

TEST(CsvReader, RequireColumnNamesTheMissingColumn) {
  std::istringstream in("a\n");
  CsvReader r(in, "in.csv");
  try {
    r.require_column("rss1_w");
    FAIL() << "no throw";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.field(), "rss1_w");
    EXPECT_EQ(e.line(), 1u);
    EXPECT_STREQ(e.what(), "in.csv:1: field 'rss1_w': required column missing from header");
  }
}

// The error of reading field `column` of the first data row with `read`.
template <class Read>
CsvError field_error(const std::string& text, Read read) {
  std::istringstream in(text);
  CsvReader r(in, "d.csv");
  CsvRow row;
  EXPECT_TRUE(r.next(row));
  try {
    read(r, row);
  } catch (const CsvError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return CsvError("", 0, "", "");
}

TEST(CsvReader, FiniteNamesLineFieldAndReasonForEveryBadValue) {
  const auto finite_b = [](const CsvReader& r, const CsvRow& row) { return r.finite(row, 1); };
  struct Case {
    const char* row;
    const char* reason;
  };
  for (const Case& c : {Case{"1,", "empty"}, Case{"1", "missing"}, Case{"1,abc", "not a number: 'abc'"},
                        Case{"1,nan", "not finite: 'nan'"}, Case{"1,-inf", "not finite: '-inf'"},
                        Case{"1,1e400", "not finite"}, Case{"1,\"\"", "empty"}}) {
    const CsvError e = field_error(std::string("a,b\n") + c.row + "\n", finite_b);
    EXPECT_EQ(e.source(), "d.csv");
    EXPECT_EQ(e.line(), 2u) << c.row;
    EXPECT_EQ(e.field(), "b") << c.row;
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << c.row << " -> " << e.reason();
    EXPECT_NE(std::string(e.what()).find("d.csv:2: field 'b': "), std::string::npos) << e.what();
  }
}

TEST(CsvReader, OptionalFiniteIsEmptyForAnAbsentColumnOrEmptyFieldAndStrictOtherwise) {
  std::istringstream in("a,b\n1,\n2,3\n4,x\n");
  CsvReader r(in, "o.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_FALSE(r.optional_finite(row, std::nullopt).has_value());
  EXPECT_FALSE(r.optional_finite(row, r.column("b")).has_value());
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(r.optional_finite(row, r.column("b")), 3.0);
  ASSERT_TRUE(r.next(row));
  EXPECT_THROW(r.optional_finite(row, r.column("b")), CsvError);
}

TEST(CsvReader, IntegerChecksTheRange) {
  const auto in_range = [](const CsvReader& r, const CsvRow& row) { return r.integer(row, 0, 0, 10); };
  EXPECT_NE(field_error("n\n11\n", in_range).reason().find("out of range [0, 10]"), std::string::npos);
  EXPECT_NE(field_error("n\n1.5\n", in_range).reason().find("not an integer"), std::string::npos);
  std::istringstream in("n\n10\n");
  CsvReader r(in, "i.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(r.integer(row, 0, 0, 10), 10);
}

TEST(CsvReader, StaysUsableAfterALineWithBrokenQuoting) {
  std::istringstream in("a,b\n1,2\n3,\"4\n5,6\n");
  CsvReader r(in, "q.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(r.finite(row, 1), 2.0);
  try {
    r.next(row);
    FAIL() << "no throw on the unterminated quote";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(e.reason().find("unterminated"), std::string::npos);
  }
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 4u);
  EXPECT_EQ(r.finite(row, 0), 5.0);
  EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, ReadsQuotedNumbersAndCrlfLineEnds) {
  std::istringstream in("id,x\r\n\"r,1\",\"2.5\"\r\n");
  CsvReader r(in, "c.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(r.text(row, 0), "r,1");
  EXPECT_EQ(r.finite(row, 1), 2.5);
}

}  // namespace
}  // namespace csv_test
}  // namespace v2vlp::io
