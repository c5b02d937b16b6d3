#pragma once
// One row of the `v2vlp solve` input CSV (two samples of one LED at one photodiode) -> the
// channel and the measurement the two-sample solvers take. The format (column names, units,
// defaults) is documented in `v2vlp solve --help`; headings are degrees clockwise from north and
// are converted to yaws here, once.

#include <cstddef>
#include <optional>
#include <string>

#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/two_sample.hpp"

namespace v2vlp::io {

struct SolveColumns {
  std::optional<std::size_t> id, noise, fov, range_change;
  std::size_t power = 0, order = 0, area = 0, gain = 0, tx1 = 0, rx1 = 0, rss1 = 0, tx2 = 0, rx2 = 0, rss2 = 0;
};

// Finds the columns in the reader's header. Throws CsvError (line 1) listing every missing
// required column.
SolveColumns solve_columns(const CsvReader& reader);

struct SolveRow {
  Channel channel;
  TwoSampleMeasurement measurement;
};

// Parses and checks one row: finite numbers, power, order, area and gain > 0, field of view in
// (0, 90] deg, a finite positive channel constant K. Throws CsvError naming the field (for K,
// the four fields of the product) on the first problem.
SolveRow parse_solve_row(const CsvReader& reader, const SolveColumns& columns, const CsvRow& row);

}  // namespace v2vlp::io
