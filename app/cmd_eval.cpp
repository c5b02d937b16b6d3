// v2vlp eval: recorded relative poses against the ground truth -> report.json, report.md, PNG plots.
#include <boost/program_options.hpp>

#include "options.hpp"
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

#include "command.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/report.hpp"

namespace po = boost::program_options;
namespace ev = v2vlp::evaluation;

namespace {

constexpr const char* kHelp = R"(usage: v2vlp eval --poses poses.csv --truth truth.csv [options]

Joins every recorded relative pose with the ground truth of both vehicles at the pose's time
and reports the error per method: the distance between the estimated and the true neighbour
centre in the ego's body frame (truth interpolated linearly in time, circularly in heading).

Inputs (columns found by name):
  poses.csv  as `v2vlp record` writes it: time_s,ego_station_id,neighbour_station_id,
             x_forward_m,y_left_m,relative_heading_deg,range_m,method,status; optional
             cov_xx,cov_xy,cov_yy [m^2], crlb_m [m], candidate_correct (0/1)
  truth.csv  time_s,station_id,east_m,north_m,heading_deg (vehicle centre, ENU metres,
             heading degrees clockwise from north)
  links.csv  time_s,ego_station_id,neighbour_station_id: one row per time step and pair with
             a visible LED->photodiode link; without it coverage is reported as null
  gnss.csv   time_s,station_id,east_m,north_m: each vehicle's simulated GNSS fix (the bridge
             writes it); needs links.csv. Adds the baseline method gnss_diff: at each pair's
             link instants (at most 10 per second) the neighbour's fix minus the ego's, both
             interpolated in time, rotated into the ego's body frame with the ego's TRUE
             heading from truth.csv (the baseline gets the heading for free)
  fixes.csv  time_s,station_id,east_m,north_m,cov_ee,cov_en,cov_nn,method,lights_used,status:
             each vehicle's own world position from the fixed lights its roof photodiode sees
             (the demo writes it; method fixed_lights). Its error is the distance between the
             fix and the vehicle's true centre at the fix's time; coverage is the share of
             truth instants with a fix of that vehicle within --coverage-window
  lights     the light map (JSON: lights with light_id, x_m, y_m, z_m, ...): the fixes'
             active zone is its lights' horizontal bounding box (where a roof photodiode sees
             lights on both sides); without it the fixes have no active zone

Per method: count (poses with a position that matched the truth), coverage, median, p95 and
RMSE of the error, error versus true range (bins), share of ambiguous outputs, and when the
columns exist crlb_m, error_over_crlb, candidate_correct_share, nees_mean and
nees_over_95_share (outside the covariance's 95 % ellipse; 0.05 when consistent); the same
for the active zone (true range <= 30 m and |y| <= 1.5 lane widths) and for the near slice
(true range <= 10 m, --near-range: the slice issue 6's targets are stated on; report.md shows
it as a second table per run). Percentiles interpolate linearly between order statistics
(numpy's default). A pose without truth for either vehicle at its time is counted as unmatched,
not evaluated.

Writes into --out: report.json, report.md, error_cdf.png, error_vs_range.png, top_view.png,
with --fixes also fix_error_cdf.png (all fixes against the active zone), and plot_data/ with
the plotted data and the gnuplot script. Prints the table and the paths.

A malformed row gets one line on stderr naming file, line and field; the rest is evaluated.
Exit status: 0 all rows valid, 1 some row rejected, 2 an input cannot be read (missing file,
malformed header, required column missing, a malformed light map), an output cannot be
written, or a bad option.
)";

}  // namespace

static int run_eval(int argc, char** argv) {
  std::string poses, truth, links, gnss, fixes, lights, scenario = "scenario", fleet = "fleet", out = "eval";
  long long ego = -1;
  ev::Options options;
  po::options_description opts("Options");
  opts.add_options()
      ("help,h", "show this help")
      ("poses", po::value(&poses), "poses.csv (required)")
      ("truth", po::value(&truth), "truth.csv (required)")
      ("links", po::value(&links), "links.csv (optional: coverage)")
      ("gnss", po::value(&gnss), "gnss.csv (optional, needs --links: the gnss_diff baseline)")
      ("fixes", po::value(&fixes), "fixes.csv (optional: each vehicle's own position from the fixed lights)")
      ("lights", po::value(&lights), "light map JSON (optional: the fixes' active zone, its lights' bounding box)")
      ("scenario", po::value(&scenario)->default_value(scenario), "scenario name in the report")
      ("fleet-name", po::value(&fleet)->default_value(fleet), "fleet name in the report")
      ("out", po::value(&out)->default_value(out), "output directory (created if needed)")
      ("ego", po::value(&ego), "station id of the ego in the top view (default: the one with the most poses)")
      ("coverage-window", po::value(&options.coverage_window_s)->default_value(options.coverage_window_s),
       "a pose within this of a link instant covers it [s]")
      ("lane-width", po::value(&options.lane_width_m)->default_value(options.lane_width_m), "lane width [m]")
      ("zone-lanes", po::value(&options.active_zone_lanes)->default_value(options.active_zone_lanes),
       "active zone lateral half-width [lane widths]")
      ("zone-range", po::value(&options.active_zone_range_m)->default_value(options.active_zone_range_m),
       "active zone range [m]")
      ("near-range", po::value(&options.near_range_m)->default_value(options.near_range_m),
       "near slice: true range up to this [m]")
      ("range-bin", po::value(&options.range_bin_m)->default_value(options.range_bin_m), "error-versus-range bin [m]")
      ("truth-max-gap", po::value(&options.truth.max_gap_s)->default_value(options.truth.max_gap_s),
       "truth samples farther apart than this are a gap, not interpolated [s]")
      ("no-plots", "write report.json and report.md only");
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm, kHelp)) return *done;
  if (poses.empty() || truth.empty()) {
    std::cerr << "v2vlp eval: --poses and --truth are required (see v2vlp eval --help)\n";
    return 2;
  }
  if (!gnss.empty() && links.empty()) {
    std::cerr << "v2vlp eval: --gnss needs --links (gnss_diff is computed at the link instants)\n";
    return 2;
  }
  if (vm.count("ego") && (ego < 0 || ego > std::numeric_limits<std::uint32_t>::max())) {
    std::cerr << "v2vlp eval: --ego must be a station id in [0, 4294967295]\n";
    return 2;
  }
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    std::cerr << "v2vlp eval: " << e.what() << "\n";
    return 2;
  }

  ev::RunFiles files;
  files.scenario = scenario;
  files.fleet = fleet;
  files.poses_path = poses;
  files.truth_path = truth;
  if (!links.empty()) files.links_path = links;
  if (!gnss.empty()) files.gnss_path = gnss;
  if (!fixes.empty()) files.fixes_path = fixes;
  if (!lights.empty()) files.lights_path = lights;
  if (vm.count("ego")) files.top_view_ego = static_cast<std::uint32_t>(ego);

  ev::Report report;
  try {
    report = ev::evaluate({ev::load_run(files)}, options);
  } catch (const ev::InputError& e) {
    std::cerr << "v2vlp eval: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "v2vlp eval: " << e.what() << "\n";
    return 2;
  }
  const ev::RunResult& run = report.runs.front();
  for (const auto& msg : run.rejected) std::cerr << "v2vlp eval: " << msg << "\n";
  if (run.unmatched() > 0)
    std::cerr << "v2vlp eval: " << run.unmatched() << " pose(s) without truth at their time, not evaluated ("
              << run.unmatched_outside_span << " outside the truth's span, " << run.unmatched_in_gap << " in gaps, "
              << run.unmatched_unknown_station << " unknown station, " << run.unmatched_self << " neighbour = ego)\n";

  ev::WrittenFiles written;
  try {
    written = ev::write_report(report, out, vm.count("no-plots") == 0);
  } catch (const std::exception& e) {
    std::cerr << "v2vlp eval: " << e.what() << "\n";
    return 2;
  }
  for (const auto& w : written.warnings) std::cerr << "v2vlp eval: warning: " << w << "\n";

  std::cout << "## " << run.scenario << " / " << run.fleet << "\n\n" << ev::run_table_markdown(run) << "\n";
  std::cout << "report: " << written.report_json << "\n        " << written.report_md << "\n";
  for (const auto& p : written.plots) std::cout << "plot:   " << p << "\n";
  if (!run.rejected.empty()) {
    std::cerr << "v2vlp eval: " << run.rejected.size() << " row(s) rejected\n";
    return 1;
  }
  return 0;
}

V2VLP_COMMAND("eval", "accuracy of recorded poses against ground truth: report.json, report.md, plots", run_eval);
