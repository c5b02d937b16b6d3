#include "v2vlp/evaluation/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "v2vlp/evaluation/plots.hpp"
#include "v2vlp/evaluation/targets.hpp"

namespace v2vlp::evaluation {

namespace {

using Json = nlohmann::ordered_json;  // insertion order: the report's keys keep a stable order

Json number(std::optional<double> v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}
Json number(double v) { return number(std::optional<double>(v)); }
Json count(std::optional<std::size_t> v) {
  if (!v) return nullptr;
  return *v;
}

Json stats_json(const SubsetStats& s, bool with_counts) {
  Json j;
  j["count"] = s.errors.count;
  j["coverage"] = number(s.coverage);
  j["median_m"] = number(s.errors.median_m);
  j["p95_m"] = number(s.errors.p95_m);
  j["rmse_m"] = number(s.errors.rmse_m);
  j["mean_m"] = number(s.errors.mean_m);
  j["max_m"] = number(s.errors.max_m);
  j["ambiguous_share"] = number(s.ambiguous_share);
  j["candidate_correct_share"] = number(s.candidate_correct_share);
  j["crlb_m"] = number(s.crlb_m);
  j["error_over_crlb"] = number(s.error_over_crlb);
  j["nees_mean"] = number(s.nees_mean);
  j["nees_over_95_share"] = number(s.nees_over_95_share);
  if (with_counts) j["outputs"] = s.outputs;
  j["link_instants"] = count(s.link_instants);
  j["covered_link_instants"] = count(s.covered_link_instants);
  if (s.truth_instants || s.covered_truth_instants) {  // fix methods only: their coverage's counts
    j["truth_instants"] = count(s.truth_instants);
    j["covered_truth_instants"] = count(s.covered_truth_instants);
  }
  return j;
}

Json method_json(const MethodResult& m) {
  Json j = stats_json(m.all, false);
  j["outputs"] = m.rows;
  j["without_position"] = m.without_position;
  j["unmatched"] = m.unmatched;
  j["kind"] = m.absolute ? "absolute_fix" : "relative_pose";  // fixes.csv or poses.csv (gnss_diff: relative)
  Json bins = Json::array();
  for (const RangeBin& b : m.by_range) {
    Json jb;
    jb["from_m"] = number(b.from_m);
    jb["to_m"] = number(b.to_m);
    jb["count"] = b.errors.count;
    jb["median_m"] = number(b.errors.median_m);
    jb["p95_m"] = number(b.errors.p95_m);
    jb["rmse_m"] = number(b.errors.rmse_m);
    bins.push_back(std::move(jb));
  }
  j["error_vs_range"] = std::move(bins);  // a fix method: [] (no range)
  j["active_zone"] = stats_json(m.active_zone, true);
  j["near"] = m.absolute ? Json(nullptr) : stats_json(m.near, true);  // a fix has no neighbour
  return j;
}

Json inputs_json(const RunResult& r) {
  Json j;
  j["poses"] = r.poses_source;
  j["truth"] = r.truth_source;
  j["links"] = r.links_source.empty() ? Json(nullptr) : Json(r.links_source);
  j["pose_rows"] = r.pose_rows;
  j["truth_rows"] = r.truth_rows;
  j["link_rows"] = r.links_source.empty() ? Json(nullptr) : Json(r.link_rows);
  const bool gnss = !r.gnss_source.empty();
  j["gnss"] = gnss ? Json(r.gnss_source) : Json(nullptr);
  j["gnss_rows"] = gnss ? Json(r.gnss_rows) : Json(nullptr);
  j["gnss_diff_instants"] = gnss ? Json(r.gnss_diff_instants) : Json(nullptr);
  j["gnss_diff_without_fix"] = gnss ? Json(r.gnss_diff_without_fix) : Json(nullptr);
  j["gnss_diff_without_heading"] = gnss ? Json(r.gnss_diff_without_heading) : Json(nullptr);
  j["gnss_diff_recorded_replaced"] = gnss ? Json(r.gnss_diff_recorded_replaced) : Json(nullptr);
  j["rejected_rows"] = r.rejected.size();
  j["unmatched_poses"] = r.unmatched();
  j["unmatched_outside_truth_span"] = r.unmatched_outside_span;
  j["unmatched_in_truth_gap"] = r.unmatched_in_gap;
  j["unmatched_unknown_station"] = r.unmatched_unknown_station;
  j["unmatched_neighbour_is_ego"] = r.unmatched_self;
  j["link_instants"] = count(r.link_instants);
  j["active_zone_link_instants"] = count(r.active_zone_link_instants);
  j["near_link_instants"] = count(r.near_link_instants);
  j["link_instants_without_truth"] = r.links_source.empty() ? Json(nullptr) : Json(r.link_instants_without_truth);
  j["top_view_ego"] = r.top_view_ego ? Json(*r.top_view_ego) : Json(nullptr);
  const bool fixes = !r.fixes_source.empty(), lights = !r.lights_source.empty();
  j["fixes"] = fixes ? Json(r.fixes_source) : Json(nullptr);
  j["fix_rows"] = fixes ? Json(r.fix_rows) : Json(nullptr);
  j["lights"] = lights ? Json(r.lights_source) : Json(nullptr);
  j["light_count"] = lights ? Json(r.light_count) : Json(nullptr);
  if (r.lights_zone) {
    Json z;
    z["min_east_m"] = number(r.lights_zone->min_east_m);
    z["max_east_m"] = number(r.lights_zone->max_east_m);
    z["min_north_m"] = number(r.lights_zone->min_north_m);
    z["max_north_m"] = number(r.lights_zone->max_north_m);
    j["lights_zone"] = std::move(z);
  } else {
    j["lights_zone"] = nullptr;
  }
  j["truth_instants"] = count(r.truth_instants);
  j["lights_zone_truth_instants"] = count(r.lights_zone_truth_instants);
  return j;
}

// The gnss_diff baseline, in report.json's definitions and report.md's method description.
constexpr const char* kGnssDiffDefinition =
    "baseline from gnss.csv: at the link instants of links.csv, at most one per gnss_diff_period_s per pair, the "
    "neighbour's simulated GNSS fix minus the ego's (each interpolated linearly in time to the instant), rotated "
    "into the ego's body frame with the ego's TRUE heading from truth.csv, so this baseline gets the heading for "
    "free; an instant without a fix of either vehicle gives no output";

// The fixed-light fixes, in report.json's definitions and report.md's method description.
constexpr const char* kFixedLightsDefinition =
    "each vehicle's own world position from the fixed lights its roof photodiode sees (the methods of fixes.csv), "
    "not a relative pose; error = distance between the fix and the station's true centre interpolated from "
    "truth.csv at the fix's time; near and error_vs_range do not apply";
constexpr const char* kFixedLightsZoneDefinition =
    "the true centre inside the horizontal bounding box of the light map's lights (min/max x and y, edges "
    "included; inputs.lights_zone), after seed 001: where a roof photodiode sees lights on both sides, excluding "
    "the approaches where it sees lights on one side only; no zone without a light map";
constexpr const char* kFixedLightsCoverageDefinition =
    "share of truth instants (rows of truth.csv) with a fix of that station within +-coverage_window_s; in "
    "active_zone over the truth instants inside the lights' zone";

Json definitions_json(const Options& o) {
  Json d;
  d["error"] = "distance between the estimated and the true neighbour centre in the ego's body frame; truth "
               "interpolated linearly in time (circularly in heading) for both vehicles at the pose's time";
  d["count"] = "poses with a position that matched the truth, any status";
  d["coverage"] = "share of link instants (ego, neighbour, time step with a visible LED->photodiode link, links.csv) "
                  "with a pose of the method for that pair within +-coverage_window_s; null without links.csv";
  d["percentile"] = "linear interpolation between order statistics (Hyndman-Fan 7, numpy default)";
  d["rmse_m"] = "square root of the mean squared error";
  d["error_vs_range"] = "statistics in bins of range_bin_m of the true range";
  char zone[256];
  std::snprintf(zone, sizeof zone,
                "true neighbour centre within %g m of the ego centre and |y_left| <= %g m (%g lane widths of %g m)",
                o.active_zone_range_m, o.active_zone_half_width_m(), o.active_zone_lanes, o.lane_width_m);
  d["active_zone"] = zone;
  char near[256];
  std::snprintf(near, sizeof near,
                "true neighbour centre within %g m of the ego centre, any direction (issue 6's targets: links within "
                "10 m); decided from the truth, coverage over the link instants in that range",
                o.near_range_m);
  d["near"] = near;
  d["ambiguous_share"] = "outputs with status ambiguous over all outputs of the method";
  d["crlb_m"] = "median of the Cramer-Rao bound's position standard deviation (crlb_m column)";
  d["error_over_crlb"] = "median of error / crlb_m";
  d["candidate_correct_share"] = "share of outputs with candidate_correct = 1";
  d["nees_mean"] = "mean of e^T C^-1 e over poses with a positive-definite covariance (2 when consistent)";
  d["nees_over_95_share"] =
      "share of those poses with e^T C^-1 e > 5.99 (outside the covariance's 95 % ellipse; 0.05 when consistent)";
  d["gnss_diff"] = kGnssDiffDefinition;
  d["fixed_lights"] = kFixedLightsDefinition;
  d["active_zone_fixed_lights"] = kFixedLightsZoneDefinition;
  d["coverage_fixed_lights"] = kFixedLightsCoverageDefinition;
  d["nees_mean_fixed_lights"] = "for fix methods: e = fix - true centre in ENU, C from cov_ee, cov_en, cov_nn";
  return d;
}

Json settings_json(const Options& o) {
  Json s;
  s["coverage_window_s"] = number(o.coverage_window_s);
  s["lane_width_m"] = number(o.lane_width_m);
  s["active_zone_lanes"] = number(o.active_zone_lanes);
  s["active_zone_half_width_m"] = number(o.active_zone_half_width_m());
  s["active_zone_range_m"] = number(o.active_zone_range_m);
  s["near_range_m"] = number(o.near_range_m);
  s["range_bin_m"] = number(o.range_bin_m);
  s["gnss_diff_period_s"] = number(o.gnss_diff_period_s);
  s["truth_max_gap_s"] = number(o.truth.max_gap_s);
  s["truth_time_tolerance_s"] = number(o.truth.time_tolerance_s);
  return s;
}

std::string cell(std::optional<double> v, int decimals) {
  if (!v || !std::isfinite(*v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(p.string() + ": cannot write");
}

Json targets_json(const std::vector<TargetsCheck>& checks) {
  Json a = Json::array();
  for (const TargetsCheck& c : checks)
    for (const Target& t : c.targets) {
      Json j;
      j["scenario"] = c.scenario;
      j["fleet"] = c.fleet;
      j["lighting"] = to_string(c.lighting);
      j["method"] = c.method;
      j["subset"] = "near";
      j["target"] = t.name;
      j["description"] = t.description;
      j["comparison"] = t.at_least ? ">=" : "<=";
      j["threshold"] = number(t.threshold);
      j["value"] = number(t.value);  // null when not measured (or an infinite ratio: see detail)
      j["verdict"] = to_string(t.verdict);
      j["detail"] = t.detail;
      a.push_back(std::move(j));
    }
  return a;
}

std::string target_value_cell(const Target& t) {
  if (!t.value) return "–";
  if (std::isinf(*t.value)) return "inf";
  return cell(t.value, t.name.rfind("median_ratio", 0) == 0 ? 1 : 3);
}

}  // namespace

std::string report_json(const Report& report, const std::vector<TargetsCheck>* targets) {
  Json j;
  j["generator"] = "v2vlp eval";
  j["definitions"] = definitions_json(report.options);
  j["settings"] = settings_json(report.options);
  Json scenarios = Json::object();
  for (const RunResult& r : report.runs) {
    Json methods = Json::object();
    for (const MethodResult& m : r.methods) methods[m.method] = method_json(m);
    Json run;
    run["inputs"] = inputs_json(r);
    run["methods"] = std::move(methods);
    scenarios[r.scenario][r.fleet] = std::move(run);
  }
  j["scenarios"] = std::move(scenarios);
  if (targets) j["targets"] = targets_json(*targets);
  return j.dump(2) + "\n";
}

std::string run_table_markdown(const RunResult& r) {
  std::ostringstream md;
  md << "| method | count | coverage | median [m] | p95 [m] | RMSE [m] | ambiguous | CRLB [m] | error/CRLB | "
        "candidate correct | outside 95 % | zone count | zone coverage | zone median [m] | zone p95 [m] |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const MethodResult& m : r.methods) {
    md << "| " << m.method << " | " << m.all.errors.count << " | " << cell(m.all.coverage, 3) << " | "
       << cell(m.all.errors.median_m, 3) << " | " << cell(m.all.errors.p95_m, 3) << " | " << cell(m.all.errors.rmse_m, 3)
       << " | " << cell(m.all.ambiguous_share, 3) << " | " << cell(m.all.crlb_m, 3) << " | "
       << cell(m.all.error_over_crlb, 2) << " | " << cell(m.all.candidate_correct_share, 3) << " | "
       << cell(m.all.nees_over_95_share, 3) << " | " << m.active_zone.errors.count << " | "
       << cell(m.active_zone.coverage, 3) << " | "
       << cell(m.active_zone.errors.median_m, 3) << " | " << cell(m.active_zone.errors.p95_m, 3) << " |\n";
  }
  if (r.methods.empty()) md << "| (no poses) | 0 | – | – | – | – | – | – | – | – | – | 0 | – | – | – |\n";
  return md.str();
}

std::string near_table_markdown(const RunResult& r, const Options& o) {
  std::ostringstream md;
  md << "Within " << o.near_range_m << " m (the targets' slice):\n\n"
     << "| method | count | coverage | median [m] | p95 [m] | RMSE [m] | CRLB [m] | error/CRLB | candidate correct | "
        "outside 95 % |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const MethodResult& m : r.methods) {
    if (m.absolute) continue;  // a fix has no neighbour, so no near slice
    const SubsetStats& n = m.near;
    md << "| " << m.method << " | " << n.errors.count << " | " << cell(n.coverage, 3) << " | "
       << cell(n.errors.median_m, 3) << " | " << cell(n.errors.p95_m, 3) << " | " << cell(n.errors.rmse_m, 3) << " | "
       << cell(n.crlb_m, 3) << " | " << cell(n.error_over_crlb, 2) << " | " << cell(n.candidate_correct_share, 3)
       << " | " << cell(n.nees_over_95_share, 3) << " |\n";
  }
  if (r.methods.empty()) md << "| (no poses) | 0 | – | – | – | – | – | – | – | – |\n";
  return md.str();
}

std::string targets_markdown(const TargetsCheck& c) {
  std::ostringstream md;
  if (c.targets.empty()) {
    md << "No targets for fleet " << c.fleet << " by " << to_string(c.lighting) << ".\n";
    return md.str();
  }
  md << "| target (" << c.method << ", within " << c.near_range_m << " m) | measured | threshold | verdict | detail |\n"
     << "|---|---:|---:|---|---|\n";
  for (const Target& t : c.targets) {
    md << "| " << t.description << " | " << target_value_cell(t) << " | " << (t.at_least ? "≥ " : "≤ ")
       << cell(t.threshold, t.name.rfind("median_ratio", 0) == 0 ? 1 : t.name == "coverage" ? 2 : 3) << " | "
       << (t.verdict == Verdict::fail ? "**fail**" : to_string(t.verdict)) << " | " << t.detail << " |\n";
  }
  md << "\n" << c.passed() << " passed, " << c.failed() << " failed, " << c.not_measured() << " not measured.\n";
  return md.str();
}

std::string report_markdown(const Report& report, const std::vector<TargetsCheck>* targets) {
  std::ostringstream md;
  const Options& o = report.options;
  md << "# v2vlp accuracy report\n\n"
     << "Error: distance between the estimated and the true neighbour centre in the ego's body frame. "
     << "Percentiles interpolate linearly between order statistics. Coverage: share of visible-link instants "
     << "with a pose within ±" << o.coverage_window_s << " s (– without links.csv). Active zone: true range ≤ "
     << o.active_zone_range_m << " m and |y| ≤ " << o.active_zone_half_width_m() << " m (" << o.active_zone_lanes
     << " lanes of " << o.lane_width_m << " m). – means not available.\n";
  bool gnss = false;
  for (const RunResult& r : report.runs) gnss = gnss || !r.gnss_source.empty();
  if (gnss)
    md << "\nMethod gnss_diff: " << kGnssDiffDefinition << " (gnss_diff_period_s = " << o.gnss_diff_period_s
       << " s).\n";
  bool fixes = false;
  for (const RunResult& r : report.runs) fixes = fixes || !r.fixes_source.empty();
  if (fixes)
    md << "\nMethod fixed_lights: " << kFixedLightsDefinition << ". Its coverage: share of truth instants with a fix "
       << "of that vehicle within ±" << o.coverage_window_s << " s. Its active zone: " << kFixedLightsZoneDefinition
       << ".\n";
  for (const RunResult& r : report.runs) {
    md << "\n## " << r.scenario << " / " << r.fleet << "\n\n" << run_table_markdown(r);
    md << "\n" << near_table_markdown(r, o);
    md << "\nInputs: " << r.pose_rows << " pose rows (" << r.poses_source << "), " << r.truth_rows << " truth rows ("
       << r.truth_source << ")";
    if (r.link_instants) md << ", " << *r.link_instants << " link instants (" << r.links_source << ")";
    if (!r.gnss_source.empty())
      md << ", " << r.gnss_rows << " GNSS fixes (" << r.gnss_source << "; " << r.gnss_diff_instants
         << " gnss_diff instants, " << r.gnss_diff_without_fix << " without a fix"
         << (r.gnss_diff_recorded_replaced > 0
                 ? "; they replace the " + std::to_string(r.gnss_diff_recorded_replaced) + " gnss_diff rows of " + r.poses_source
                 : std::string())
         << ")";
    md << "; " << r.rejected.size() << " rows rejected; " << r.unmatched() << " poses without truth ("
       << r.unmatched_outside_span << " outside its span, " << r.unmatched_in_gap << " in gaps, "
       << r.unmatched_unknown_station << " unknown station, " << r.unmatched_self << " neighbour = ego).\n";
    if (!r.fixes_source.empty()) {
      md << "\nFixes: " << r.fix_rows << " rows (" << r.fixes_source << ")";
      if (r.lights_zone)
        md << "; " << r.light_count << " lights (" << r.lights_source << "), zone east " << cell(r.lights_zone->min_east_m, 1)
           << " .. " << cell(r.lights_zone->max_east_m, 1) << " m, north " << cell(r.lights_zone->min_north_m, 1)
           << " .. " << cell(r.lights_zone->max_north_m, 1) << " m, " << *r.lights_zone_truth_instants << " of "
           << *r.truth_instants << " truth instants inside";
      else
        md << "; no light map, so no active zone";
      md << ". The poses without truth above include the fixes without truth.\n";
    }
  }
  if (targets) {
    md << "\n## Targets (issue 6)\n\n"
       << "Issue 6's targets (urban scenario, links within " << o.near_range_m
       << " m), measured on the window method's near slice. Ratios compare medians with the best two-sample method "
          "(rx_rotation, tx_rotation, both_rotation, range_change: the lowest near median over at least "
       << kMinComparisonPoses << " poses) and with gnss_diff (at least " << kMinComparisonPoses
       << " poses). A figure that cannot be computed is not measured, never a pass.\n";
    if (targets->empty()) md << "\nNo run to check (the targets are for the urban scenario).\n";
    for (const TargetsCheck& c : *targets)
      md << "\n### " << c.scenario << " / " << c.fleet << " (" << to_string(c.lighting) << ")\n\n"
         << targets_markdown(c);
  }
  return md.str();
}

WrittenFiles write_report(const Report& report, const std::string& out_dir, bool plots,
                          const std::vector<TargetsCheck>* targets) {
  namespace fs = std::filesystem;
  WrittenFiles w;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create directory: " + ec.message());
  const fs::path out(out_dir);
  w.report_json = (out / "report.json").string();
  w.report_md = (out / "report.md").string();
  write_file(w.report_json, report_json(report, targets));
  write_file(w.report_md, report_markdown(report, targets));
  if (plots) {
    for (const RunResult& r : report.runs) {
      const PlotFiles p = write_plots(r, report.options, (out / r.plot_dir).lexically_normal().string());
      w.plots.insert(w.plots.end(), p.pngs.begin(), p.pngs.end());
      w.warnings.insert(w.warnings.end(), p.warnings.begin(), p.warnings.end());
    }
  }
  return w;
}

}  // namespace v2vlp::evaluation
