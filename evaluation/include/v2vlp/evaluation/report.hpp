#pragma once
// The report's files: report.json (stable key order, numbers finite or null, never NaN),
// report.md (one markdown table per scenario and fleet, method rows), and the plots of
// plots.hpp in each run's plot directory.
//
// report.json:
//   {"generator":"v2vlp eval","definitions":{...},"settings":{...},
//    "scenarios":{"<scenario>":{"<fleet>":{"inputs":{...},"methods":{"<method>":{
//        "count","coverage","median_m","p95_m","rmse_m","mean_m","max_m",
//        "ambiguous_share","candidate_correct_share","crlb_m","error_over_crlb","nees_mean",
//        "outputs","without_position","unmatched","link_instants","covered_link_instants",
//        ("truth_instants","covered_truth_instants": absolute_fix only),
//        "kind" ("relative_pose", or "absolute_fix" for the methods of fixes.csv),
//        "error_vs_range":[{"from_m","to_m","count","median_m","p95_m","rmse_m"}...] ([] for a fix),
//        "active_zone":{"count","coverage","median_m","p95_m","rmse_m",...},
//        "near":{the same keys as active_zone} (null for a fix)}}}}},
//    inputs with fixes: "fixes","fix_rows","lights","light_count",
//        "lights_zone":{"min_east_m","max_east_m","min_north_m","max_north_m"} or null,
//        "truth_instants","lights_zone_truth_instants" (null when not applicable),
//    "targets":[{"scenario","fleet","lighting","method","subset","target","description",
//        "comparison","threshold","value","verdict","detail"}...]}   (only when targets are given)
// report.md: per run the method table (fix methods among the others), then the near slice's
// table ("Within 10 m", relative poses only), and with fixes a line on them; with
// targets a final "## Targets (issue 6)" section, one table per check.

#include <string>
#include <vector>

#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/targets.hpp"

namespace v2vlp::evaluation {

// `targets`: issue 6's checks (check_targets) for a "targets" array / "Targets" section;
// nullptr writes neither (an empty list writes both, saying there was no run to check).
// report_json is pretty-printed and newline-terminated.
std::string report_json(const Report& report, const std::vector<TargetsCheck>* targets = nullptr);
std::string report_markdown(const Report& report, const std::vector<TargetsCheck>* targets = nullptr);
// The markdown table of one run (header and method rows), as report.md has it.
std::string run_table_markdown(const RunResult& run);
// The run's near slice (true range <= options.near_range_m), as report.md has it below the table.
std::string near_table_markdown(const RunResult& run, const Options& options);
// One check's table (target | measured | threshold | verdict | detail) and a one-line tally.
std::string targets_markdown(const TargetsCheck& check);

struct WrittenFiles {
  std::string report_json, report_md;  // paths
  std::vector<std::string> plots;      // PNG paths written
  std::vector<std::string> warnings;   // e.g. gnuplot missing: the plots were skipped
};

// Writes report.json and report.md into out_dir (created if needed) and, when `plots`, each
// run's PNGs into out_dir/<plot_dir>. Throws std::runtime_error when a file cannot be written.
WrittenFiles write_report(const Report& report, const std::string& out_dir, bool plots = true,
                          const std::vector<TargetsCheck>* targets = nullptr);

}  // namespace v2vlp::evaluation
