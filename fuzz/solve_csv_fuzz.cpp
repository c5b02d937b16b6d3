// `v2vlp solve` input: any text through the CSV reader and the row parser, each accepted row
// through the two-sample solvers. Rejections are CsvErrors naming a field; nothing else may
// escape, and an accepted row holds only finite numbers and a valid channel.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/io/solve_csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/two_sample.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace v2vlp;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::optional<io::CsvReader> reader;
  io::SolveColumns columns;
  try {
    reader.emplace(in, "fuzz.csv");
    columns = io::solve_columns(*reader);
  } catch (const io::CsvError& e) {
    V2VLP_FUZZ_CHECK(e.source() == "fuzz.csv" && !e.reason().empty());  // (an empty input says line 0)
    return 0;
  }
  io::CsvRow row;
  for (int rows = 0; rows < 64; ++rows) {  // bounded work per input
    try {
      if (!reader->next(row)) break;
    } catch (const io::CsvError& e) {
      V2VLP_FUZZ_CHECK(e.line() >= 2);
      continue;
    }
    std::optional<io::SolveRow> parsed;
    try {
      parsed = io::parse_solve_row(*reader, columns, row);
    } catch (const io::CsvError& e) {
      V2VLP_FUZZ_CHECK(e.line() == row.line && !e.field().empty());
      continue;
    }
    const Channel& ch = parsed->channel;
    const TwoSampleMeasurement& m = parsed->measurement;
    V2VLP_FUZZ_CHECK(std::isfinite(ch.k()) && ch.k() > 0.0);
    V2VLP_FUZZ_CHECK(std::isfinite(ch.lambertian_order()) && ch.lambertian_order() > 0.0);
    V2VLP_FUZZ_CHECK(std::isfinite(ch.noise_w()));
    V2VLP_FUZZ_CHECK(ch.fov_rad() > 0.0 && ch.fov_rad() <= kPi / 2.0);
    for (double v : {m.led_yaw1, m.pd_yaw1, m.rss1_w, m.led_yaw2, m.pd_yaw2, m.rss2_w})
      V2VLP_FUZZ_CHECK(std::isfinite(v));
    V2VLP_FUZZ_CHECK(!m.range_change_m || std::isfinite(*m.range_change_m));

    const TwoSampleSolution sol = TwoSampleSolver(ch).solve(m);
    if (sol.status == SolveStatus::ok) {
      V2VLP_FUZZ_CHECK(!sol.candidates.empty());
      for (const auto& c : sol.candidates)
        V2VLP_FUZZ_CHECK(c.position.allFinite() && std::isfinite(c.range_m) && std::isfinite(c.bearing_rad));
    }
  }
  return 0;
}
