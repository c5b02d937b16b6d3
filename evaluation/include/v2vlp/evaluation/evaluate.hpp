#pragma once
// The accuracy evaluation: each recorded relative pose joined with the ground truth of both
// vehicles at the pose's time, statistics per (scenario, fleet, method), one report over any
// number of runs.
//
// Definitions (also written into report.json under "definitions"):
//  - error: distance between the estimated and the true neighbour centre in the ego's body
//    frame, true = ego_pose.to_body(neighbour_centre), both poses interpolated from truth.csv
//    at the pose's time (linear in position, circular in heading). A pose without truth for
//    either vehicle at its time (outside the span, in a gap, unknown station) is unmatched:
//    counted, not in the statistics.
//  - count: poses with a position that matched the truth. Statistics include every such pose,
//    whatever its status (an ambiguous pose was published, so its error counts).
//  - coverage: share of link instants (ego, neighbour, time) of links.csv, i.e. time steps
//    with at least one visible LED->photodiode link, for which the method published a pose
//    with a position for that (ego, neighbour) within +-coverage_window_s; null without links.csv.
//  - error versus range: the same statistics in bins of range_bin_m of the true range.
//  - active zone (after seed 001: the region where accuracy matters, rather than everywhere
//    light happens to reach): true neighbour centre within active_zone_range_m of the ego
//    centre and laterally within active_zone_lanes lane widths (|y_left| <= 1.5 * 3.5 m =
//    5.25 m by default: the ego's lane and the adjacent ones, to their outer edges). Decided
//    from the truth, so the estimate cannot move a pose in or out of the zone.
//  - near (issue 6's targets: links within 10 m): true neighbour centre within near_range_m of
//    the ego centre, any direction; decided from the truth like the active zone, with the same
//    statistics and its own coverage over the near link instants.
//  - ambiguous share: outputs with status "ambiguous" over all outputs of the method.
//  - crlb_m: median of the bound's position standard deviation; error_over_crlb: median of
//    error / bound; candidate_correct_share: share of candidate_correct = 1; nees_mean: mean
//    of e^T C^-1 e over poses with a positive-definite covariance (2 for a consistent
//    estimator); nees_over_95_share: share of those poses whose error lies outside their
//    covariance's 95 % ellipse (e^T C^-1 e > 5.99, the chi-square's 95 % point with 2 degrees
//    of freedom; 0.05 when consistent). The mean is dominated by the few gross errors (a
//    wrong minimum), the share by how often the covariance is too small. Each only when its
//    columns are in poses.csv, else null.
//  - gnss_diff (a baseline, only with gnss.csv, which needs links.csv): at the link instants of
//    each (ego, neighbour) pair, thinned to at most one per gnss_diff_period_s, the
//    neighbour's GNSS fix minus the ego's (each interpolated linearly in time to the instant,
//    with the truth's gap rules), rotated into the ego's body frame with the ego's TRUE
//    heading from truth.csv: this baseline gets the heading for free. An instant without a fix
//    of either vehicle gives no output (it lowers the coverage). Its error, coverage and every
//    statistic are then computed as for any method in poses.csv. These outputs replace any
//    gnss_diff rows in poses.csv (RunResult::gnss_diff_recorded_replaced counts them): the demo
//    writes its evaluation's outputs there, and evaluating that file again with gnss.csv gives
//    the same. Without gnss.csv, poses.csv's gnss_diff rows are evaluated as they are.
//  - fixed_lights (only with fixes.csv): each vehicle's own world position from the fixed
//    lights its roof photodiode sees, not a relative pose. Its error is the distance between
//    the fix and the station's TRUE centre interpolated from truth.csv at the fix's time (a fix
//    without truth there is unmatched, counted with the poses'). Every method of fixes.csv is
//    evaluated this way (MethodResult::absolute); near and error versus range do not apply.
//  - active zone of the fixed lights (after seed 001: where a roof photodiode sees lights on
//    both sides, excluding the approaches where it sees lights on one side only): the true
//    centre inside the light map's horizontal bounding box (min/max x and y of its lights),
//    edges included. Decided from the truth; without a light map there is no zone (empty
//    statistics, null coverage).
//  - coverage of a fix method: share of truth instants (rows of truth.csv: station, time)
//    with a fix of that station within +-coverage_window_s; over all truth instants, and in
//    the active zone over those whose true centre lies in the lights' zone. nees_mean from the
//    cov_ columns as for poses, e = fix - true centre in ENU.
//  - percentiles: see statistics.hpp (linear interpolation between order statistics).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "v2vlp/evaluation/inputs.hpp"
#include "v2vlp/evaluation/statistics.hpp"
#include "v2vlp/evaluation/truth.hpp"
#include "v2vlp/io/light_map.hpp"

namespace v2vlp::evaluation {

struct Options {
  TruthTrajectories::Options truth;
  // A pose stamped within this of a link instant covers it: at the 20 Hz beacon rate this
  // tolerates one missed update either side without counting a stale pose as coverage.
  double coverage_window_s = 0.1;
  double lane_width_m = 3.5;          // a motorway / urban arterial lane
  double active_zone_lanes = 1.5;     // lateral half-width of the active zone in lane widths
  double active_zone_range_m = 30.0;  // seed 001-style zone: the neighbours that matter
  double near_range_m = 10.0;         // issue 6's targets: links within 10 m
  double range_bin_m = 5.0;
  // gnss_diff outputs at most one pose per pair this often: 10 Hz, about the other methods'
  // update rate (the beacon rate is 20 Hz, the photodiode samples 100 Hz).
  double gnss_diff_period_s = 0.1;

  double active_zone_half_width_m() const { return active_zone_lanes * lane_width_m; }
  // Throws std::invalid_argument naming the field when a value is not finite or not > 0.
  void validate() const;
};

// One run: one scenario with one fleet. The poses, truth and links are tables as read (their
// errors are carried into the report).
struct RunInput {
  std::string scenario;
  std::string fleet;
  Table<PoseRow> poses;
  Table<TruthRow> truth;
  std::optional<Table<LinkRow>> links;
  std::optional<Table<GnssRow>> gnss;         // adds the gnss_diff method; needs links
  std::optional<Table<FixRow>> fixes;         // adds the fixed_lights method (absolute fixes)
  std::optional<io::LightMap> lights;         // the fixes' active zone: its lights' bounding box
  std::string plot_dir;                      // relative to the output directory; "" = the directory itself
  std::optional<std::uint32_t> top_view_ego;  // default: the ego with the most matched poses (gnss_diff
                                              // only when no other method has one)
};

// The same by file names; load_run reads them (InputError when one cannot be read at all).
struct RunFiles {
  std::string scenario;
  std::string fleet;
  std::string poses_path;
  std::string truth_path;
  std::optional<std::string> links_path;
  std::optional<std::string> gnss_path;
  std::optional<std::string> fixes_path;   // fixes.csv
  std::optional<std::string> lights_path;  // the light map (JSON, io/light_map.hpp)
  std::string plot_dir;
  std::optional<std::uint32_t> top_view_ego;
};
// A light map that cannot be read is an InputError too (its message names the JSON path).
RunInput load_run(const RunFiles& files);

// One pose joined with the truth (only truth-matched rows are kept). A fix of fixes.csv is
// one too, with absolute = true: ego = the fixed station, neighbour = 0, estimate and truth
// in world ENU, in_active_zone = inside the lights' zone, true_range_m = 0, near = false.
struct MatchedPose {
  double time_s = 0.0;
  std::uint32_t ego = 0, neighbour = 0;
  std::string method, status;
  bool absolute = false;  // a fix of the station's own world position, not a relative pose
  bool has_position = false;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();  // ego body frame [m] (absolute: ENU)
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();     // ego body frame [m] (absolute: ENU)
  double error_m = 0.0;                                // valid when has_position
  double true_range_m = 0.0;
  bool in_active_zone = false;
  bool near = false;  // true range <= near_range_m
  std::optional<double> crlb_m;
  std::optional<bool> candidate_correct;
  std::optional<double> nees;
};

struct SubsetStats {
  std::size_t outputs = 0;  // outputs of the method in the subset, with or without a position
  ErrorStats errors;        // over positioned, truth-matched poses
  std::optional<std::size_t> link_instants, covered_link_instants;  // without links.csv: nullopt
  // Fix methods only (coverage over truth instants, see above); nullopt for relative poses.
  std::optional<std::size_t> truth_instants, covered_truth_instants;
  std::optional<double> coverage;
  std::optional<double> ambiguous_share, candidate_correct_share, crlb_m, error_over_crlb;
  std::optional<double> nees_mean, nees_over_95_share;
};

struct RangeBin {
  double from_m = 0.0, to_m = 0.0;
  ErrorStats errors;
};

struct MethodResult {
  std::string method;
  bool absolute = false;             // from fixes.csv: near and by_range stay empty
  std::size_t rows = 0;              // valid rows of this method in poses.csv (gnss_diff: its outputs;
                                     // absolute: in fixes.csv)
  std::size_t without_position = 0;  // outputs that carried no position
  std::size_t unmatched = 0;         // rows without truth at their time
  SubsetStats all;
  SubsetStats active_zone;  // subset decided from the truth; unmatched rows are outside it
  SubsetStats near;         // the same for true range <= near_range_m
  std::vector<RangeBin> by_range;
};

// The horizontal bounding box of a light map's lights: the fixes' active zone [m, ENU].
struct LightsZone {
  double min_east_m = 0.0, max_east_m = 0.0, min_north_m = 0.0, max_north_m = 0.0;
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= min_east_m && p.x() <= max_east_m && p.y() >= min_north_m && p.y() <= max_north_m;
  }
};
// Throws std::invalid_argument when the map has no light (no zone to speak of).
LightsZone lights_zone(const io::LightMap& lights);

struct RunResult {
  std::string scenario, fleet, plot_dir;
  std::optional<std::uint32_t> top_view_ego;
  std::string poses_source, truth_source, links_source;  // links_source "" without links.csv
  std::string gnss_source;                               // "" without gnss.csv
  std::string fixes_source, lights_source;               // "" without fixes.csv / a light map
  std::size_t pose_rows = 0, truth_rows = 0, link_rows = 0, gnss_rows = 0, fix_rows = 0, light_count = 0;
  std::optional<LightsZone> lights_zone;                 // with a light map
  // With fixes.csv: truth instants (valid truth rows), and those inside the lights' zone
  // (nullopt without a light map).
  std::optional<std::size_t> truth_instants, lights_zone_truth_instants;
  std::vector<std::string> rejected;  // one message per rejected row, in poses, truth, links, gnss, fixes order
  // gnss_diff: link instants after thinning, and those without a GNSS fix of either vehicle
  // or without the ego's true heading (no output there).
  std::size_t gnss_diff_instants = 0, gnss_diff_without_fix = 0, gnss_diff_without_heading = 0;
  // gnss_diff rows of poses.csv that the outputs computed from gnss.csv replaced (a poses.csv
  // the demo wrote holds its evaluation's), and those outputs, in poses.csv's row form (line 0).
  std::size_t gnss_diff_recorded_replaced = 0;
  std::vector<PoseRow> gnss_diff_poses;
  // Poses and fixes without truth at their time.
  std::size_t unmatched_outside_span = 0, unmatched_in_gap = 0, unmatched_unknown_station = 0,
              unmatched_self = 0;  // neighbour == ego: not a relative pose
  std::optional<std::size_t> link_instants, active_zone_link_instants, near_link_instants;
  std::size_t link_instants_without_truth = 0;
  std::vector<MethodResult> methods;  // known methods in their usual order, then others by name
  std::vector<MatchedPose> matched;

  std::size_t unmatched() const {
    return unmatched_outside_span + unmatched_in_gap + unmatched_unknown_station + unmatched_self;
  }
};

struct Report {
  Options options;
  std::vector<RunResult> runs;
  std::size_t rejected_rows() const;
};

// Evaluates every run. Throws std::invalid_argument for invalid options, an empty scenario or
// fleet name, the same (scenario, fleet) twice, gnss without links, a method in both
// poses.csv and fixes.csv, or a light map without lights.
Report evaluate(const std::vector<RunInput>& runs, const Options& options);
RunResult evaluate_run(const RunInput& run, const Options& options);

}  // namespace v2vlp::evaluation
