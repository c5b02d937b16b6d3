// v2vlp solve: two-sample measurements from CSV (file or stdin) -> relative positions as CSV.
#include <algorithm>
#include <boost/program_options.hpp>

#include "options.hpp"
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/io/solve_csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/two_sample.hpp"

namespace po = boost::program_options;

namespace {

constexpr const char* kHelp = R"(usage: v2vlp solve [options] [FILE|-]

Solves recorded two-sample measurements of one LED at one photodiode (seed 000, Section 4).
Reads CSV from FILE, or from stdin when FILE is '-' or absent; writes CSV to stdout.

Input: a header row, then one measurement per row. Columns are found by name (any order;
unknown columns are ignored):
  id                 row label, copied to the output (optional; the line number when absent/empty)
  tx_power_w         LED optical power P_t [W], > 0
  lambertian_order   LED Lambertian order m, > 0 (any real)
  rx_area_m2         photodiode area A [m^2], > 0
  rx_gain            filter times concentrator gain g, > 0
  noise_w            residual offset N [W] (optional, default 0 when the column is absent or empty)
  rx_fov_deg         photodiode field-of-view semi-angle [deg], in (0, 90] (optional, default 90)
  tx_heading1_deg    LED boresight heading at sample 1 [deg clockwise from north]
  rx_heading1_deg    photodiode boresight heading at sample 1 [deg clockwise from north]
  rss1_w             reading at sample 1 [W]
  tx_heading2_deg    LED boresight heading at sample 2
  rx_heading2_deg    photodiode boresight heading at sample 2
  rss2_w             reading at sample 2 [W]
  range_change_m     eps = d2 - d1 from the accelerometers [m] (optional; empty or absent: unknown)
The channel constant is K = tx_power_w * rx_area_m2 * rx_gain * (m + 1) / (2 pi); a calibrated
A*g (v2vlp calibrate) goes in rx_area_m2 with rx_gain = 1.

Method (chosen from the data): range_change when range_change_m is given and non-zero, else
rx_rotation / tx_rotation / both_rotation by which boresight turned by more than
--rotation-threshold-deg (heading differences wrap: 359 -> 1 deg is a 2 deg turn).

Output header:
  id,status,method,candidate,n_candidates,east_m,north_m,range_m,bearing_deg
one row per candidate (candidate 0 .. n-1, 0 the preferred one). When there is none, a single
row with n_candidates = 0 and the other numbers empty.
  east_m, north_m  LED position minus photodiode position at sample 2, east and north [m]
  range_m          their distance [m]
  bearing_deg      direction photodiode -> LED [deg clockwise from north, 0..360)
  status           ok | degenerate (no position information: no rotation, rss <= noise, ...) |
                   no_solution (no candidate passes the physical filters) | invalid
  method           rx_rotation | tx_rotation | both_rotation | range_change; empty for invalid
                   rows (a rejected row is not dispatched)

A malformed row (missing or non-numeric field, NaN/inf, non-positive power, order, area or
gain, field of view outside (0, 90]) gets status invalid and one line on stderr naming its
line, id and field; every other row is still solved.
Exit status: 0 all rows valid, 1 some row rejected, 2 the input cannot be read (missing file,
no header, a required column missing, bad option).
)";

// Quotes a field when CSV needs it.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos && (s.empty() || (s.front() != ' ' && s.back() != ' ')))
    return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

static int run_solve(int argc, char** argv) {
  double min_range = v2vlp::TwoSampleSolver::Options{}.min_range_m;
  double max_range = std::numeric_limits<double>::infinity();
  double threshold_deg = v2vlp::rad_to_deg(v2vlp::TwoSampleSolver::Options{}.rotation_threshold_rad);
  std::string input = "-";
  po::options_description opts("Options");
  opts.add_options()
      ("help,h", "show this help")
      ("min-range", po::value(&min_range)->default_value(min_range),
       "discard candidates closer than this [m] (seed 000: 1 cm)")
      ("max-range", po::value(&max_range), "discard candidates farther than this [m] (default: no limit)")
      ("rotation-threshold-deg", po::value(&threshold_deg)->default_value(threshold_deg, "0.0573 (1 mrad)"),
       "a boresight turn at or below this counts as no rotation [deg]")
      ("input", po::value(&input), "input CSV, '-' for stdin");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm, kHelp, &pos)) return *done;

  v2vlp::TwoSampleSolver::Options options;
  options.min_range_m = min_range;
  options.max_range_m = std::isinf(max_range) ? options.max_range_m : max_range;
  options.rotation_threshold_rad = v2vlp::deg_to_rad(threshold_deg);
  // Throws std::invalid_argument on bad options; main() reports it with exit status 2.
  const v2vlp::TwoSampleSolver option_check(v2vlp::Channel::from_constants(1.0, 1.0, 0.0, v2vlp::kPi / 2.0), options);
  (void)option_check;

  v2vlp::app::InputSource opened;
  if (!v2vlp::app::open_input(input, "solve", opened)) return 2;
  std::istream* in = opened.stream;
  const std::string& source = opened.source;

  std::optional<v2vlp::io::CsvReader> reader;
  v2vlp::io::SolveColumns col;
  try {
    reader.emplace(*in, source);
    col = v2vlp::io::solve_columns(*reader);
  } catch (const v2vlp::io::CsvError& e) {
    std::cerr << "v2vlp solve: " << e.what() << "\n";
    return 2;
  }

  std::ostream& out = std::cout;
  out << "id,status,method,candidate,n_candidates,east_m,north_m,range_m,bearing_deg\n";
  std::size_t rejected = 0, rows = 0;
  const auto reject = [&](std::size_t line, const std::string& id, bool has_id, const std::string& field,
                          const std::string& reason) {
    ++rejected;
    std::cerr << "v2vlp solve: " << source << ":" << line << ": ";
    if (has_id) std::cerr << "row '" << id << "': ";
    if (!field.empty()) std::cerr << "field '" << field << "': ";
    std::cerr << reason << "\n";
    out << csv_field(id) << ",invalid,,,0,,,,\n";
  };

  v2vlp::io::CsvRow row;
  for (;;) {
    try {
      if (!reader->next(row)) break;
    } catch (const v2vlp::io::CsvError& e) {
      ++rows;
      reject(e.line(), std::to_string(e.line()), false, e.field(), e.reason());
      continue;
    }
    ++rows;
    const bool has_id = col.id && !reader->empty(row, *col.id);
    const std::string id = has_id ? std::string(reader->text(row, *col.id)) : std::to_string(row.line);

    std::optional<v2vlp::io::SolveRow> parsed;
    try {
      parsed = v2vlp::io::parse_solve_row(*reader, col, row);
    } catch (const v2vlp::io::CsvError& e) {
      reject(row.line, id, has_id, e.field(), e.reason());
      continue;
    }

    const v2vlp::TwoSampleSolution sol = v2vlp::TwoSampleSolver(parsed->channel, options).solve(parsed->measurement);
    if (sol.status == v2vlp::SolveStatus::invalid) {
      // Every field passed the checks above, so this is the solver's own verdict.
      reject(row.line, id, has_id, "", "rejected by the solver: " + sol.message);
      continue;
    }
    const std::string head = csv_field(id) + "," + v2vlp::to_string(sol.status) + "," + v2vlp::to_string(sol.method) + ",";
    const std::string count = std::to_string(sol.candidates.size());
    if (sol.candidates.empty()) {
      out << head << "," << count << ",,,,\n";
      continue;
    }
    for (std::size_t i = 0; i < sol.candidates.size(); ++i) {
      const auto& c = sol.candidates[i];
      using v2vlp::io::format_double;
      out << head << i << "," << count << "," << format_double(c.position.x()) << "," << format_double(c.position.y())
          << "," << format_double(c.range_m) << "," << format_double(v2vlp::yaw_to_heading_deg(c.bearing_rad)) << "\n";
    }
  }
  out.flush();
  if (in->bad()) {
    std::cerr << "v2vlp solve: " << source << ": read error after " << rows << " rows\n";
    return 2;
  }
  return rejected > 0 ? 1 : 0;
}

V2VLP_COMMAND("solve", "solve two-sample measurements (CSV in, relative positions out)", run_solve);
