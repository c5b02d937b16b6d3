// The evaluation of two vehicles on known trajectories (fixture.hpp) whose poses are the truth
// plus known offsets: errors, statistics, coverage, active zone, range bins and report.json
// against values worked out by hand.
#include "v2vlp/evaluation/evaluate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixture.hpp"
#include "v2vlp/evaluation/plots.hpp"
#include "v2vlp/evaluation/report.hpp"

namespace v2vlp::evaluation {
namespace evaluate_test {  // the file's own names: test files share unity batches
namespace {

using test::method;

using test::planned_poses;
using test::true_relative;

// Offsets go through round-trip CSV and two rotations of 10-40 m coordinates: a few ulps.
constexpr double kRounding = 1e-12;
// Planned pose times are at least 0.1 s apart per (method, neighbour); CSV round-trips them exactly.
constexpr double kTimeMatch = 1e-9;

RunInput fixture_run(bool with_links) {
  RunInput run;
  run.scenario = "known";
  run.fleet = "single";
  std::istringstream poses(test::poses_csv(planned_poses())), truth(test::truth_csv()), links(test::links_csv());
  run.poses = read_poses(poses, "poses.csv");
  run.truth = read_truth(truth, "truth.csv");
  if (with_links) run.links = read_links(links, "links.csv");
  return run;
}

// Between truth samples at 0.1 s, coverage windows of 0.08 s keep every pose-to-link distance
// (0.05 s or >= 0.1 s by construction) clear of the threshold.
Options fixture_options() {
  Options o;
  o.coverage_window_s = 0.08;
  return o;
}

TEST(Evaluate, ErrorOfEachPoseIsTheOffsetPutIntoIt) {
  const RunResult r = evaluate_run(fixture_run(false), fixture_options());
  const auto plan = planned_poses();
  std::size_t checked = 0;
  for (const MatchedPose& mp : r.matched) {
    if (!mp.has_position) continue;
    const auto it = std::find_if(plan.begin(), plan.end(), [&](const test::PlannedPose& p) {
      return p.method == mp.method && p.neighbour == mp.neighbour && std::abs(p.t - mp.time_s) < kTimeMatch;
    });
    ASSERT_NE(it, plan.end());
    EXPECT_NEAR(mp.error_m, it->error, kRounding) << mp.method << " t=" << mp.time_s;
    EXPECT_NEAR((mp.truth - true_relative(mp.time_s, mp.neighbour)).norm(), 0.0, kRounding);
    ++checked;
  }
  EXPECT_EQ(checked, 13u + 4u);  // window: 10 of station 2, 2 of station 4, 1 of station 5; gnss_diff: 4
}

TEST(Evaluate, InterpolatesTheEgoHeadingAcrossNorthWhenJoining) {
  // t = 0.25 s lies between truth samples that read 359 and 1 deg: heading 0 exactly.
  RunInput run = fixture_run(false);
  std::istringstream one(
      "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status\n"
      "0.25,1,2,11.25,-2,0,11.43,window,ok\n");  // heading 0: forward = north, left = west
  run.poses = read_poses(one, "one.csv");
  const RunResult r = evaluate_run(run, fixture_options());
  ASSERT_EQ(r.matched.size(), 1u);
  EXPECT_NEAR(r.matched[0].truth.x(), 11.25, kRounding);  // 10 + 5 * 0.25 north
  EXPECT_NEAR(r.matched[0].truth.y(), -2.0, kRounding);   // 2 m east = to the right
  EXPECT_NEAR(r.matched[0].error_m, 0.0, kRounding);
}

TEST(Evaluate, StatisticsPerMethodMatchTheHandComputedValues) {
  const RunResult r = evaluate_run(fixture_run(true), fixture_options());
  ASSERT_EQ(r.methods.size(), 2u);
  EXPECT_EQ(r.methods[0].method, "window");  // the report's method order, not the file's
  EXPECT_EQ(r.methods[1].method, "gnss_diff");

  const MethodResult& w = method(r, "window");
  EXPECT_EQ(w.rows, 16u);
  EXPECT_EQ(w.without_position, 1u);
  EXPECT_EQ(w.unmatched, 2u);
  // errors 0.01 .. 0.10, 0.5, 0.5, 0.7: the 7th of 13 is 0.07;
  // p95: h = 12 * 0.95 = 11.4 -> 0.5 + 0.4 * (0.7 - 0.5) = 0.58;
  // RMSE: sqrt((0.0385 + 0.25 + 0.25 + 0.49) / 13).
  EXPECT_EQ(w.all.errors.count, 13u);
  EXPECT_NEAR(*w.all.errors.median_m, 0.07, kRounding);
  EXPECT_NEAR(*w.all.errors.p95_m, 0.58, kRounding);
  EXPECT_NEAR(*w.all.errors.rmse_m, std::sqrt(1.0285 / 13.0), kRounding);
  EXPECT_NEAR(*w.all.ambiguous_share, 1.0 / 16.0, kRounding);
  EXPECT_FALSE(w.all.crlb_m || w.all.error_over_crlb || w.all.candidate_correct_share || w.all.nees_mean ||
               w.all.nees_over_95_share);

  const MethodResult& g = method(r, "gnss_diff");
  EXPECT_EQ(g.all.errors.count, 4u);
  EXPECT_NEAR(*g.all.errors.median_m, 2.5, kRounding);
  EXPECT_NEAR(*g.all.errors.p95_m, 3.85, kRounding);  // h = 2.85
  EXPECT_NEAR(*g.all.errors.rmse_m, std::sqrt(30.0 / 4.0), kRounding);
  EXPECT_NEAR(*g.all.ambiguous_share, 0.0, kRounding);

  EXPECT_EQ(r.unmatched_outside_span, 1u);
  EXPECT_EQ(r.unmatched_unknown_station, 1u);
  EXPECT_EQ(r.unmatched(), 2u);
}

TEST(Evaluate, CoverageCountsLinkInstantsWithAPositionedPoseNearby) {
  const RunResult r = evaluate_run(fixture_run(true), fixture_options());
  ASSERT_TRUE(r.link_instants);
  EXPECT_EQ(*r.link_instants, 20u);  // the duplicate row counts once
  // window poses at 0.05 .. 0.95 s cover the instants 0.0 .. 1.0 s (11); the degenerate
  // output at 1.5 s has no position and covers nothing.
  EXPECT_EQ(*method(r, "window").all.covered_link_instants, 11u);
  EXPECT_NEAR(*method(r, "window").all.coverage, 11.0 / 20.0, kRounding);
  // gnss_diff at 0.3, 0.6, 0.9, 1.2 s covers exactly those four instants.
  EXPECT_NEAR(*method(r, "gnss_diff").all.coverage, 4.0 / 20.0, kRounding);
}

TEST(Evaluate, CoverageIsNullWithoutLinks) {
  const RunResult r = evaluate_run(fixture_run(false), fixture_options());
  EXPECT_FALSE(r.link_instants);
  for (const auto& m : r.methods) {
    EXPECT_FALSE(m.all.coverage);
    EXPECT_FALSE(m.active_zone.coverage);
  }
}

TEST(Evaluate, ActiveZoneKeepsNeighboursWithin30MetresAndOneAndAHalfLanesFromTheTruth) {
  const Options o = fixture_options();
  const RunResult r = evaluate_run(fixture_run(true), o);
  const MethodResult& w = method(r, "window");
  // Station 2 stays in the zone while the window poses run (|y| <= 2.8 m, range <= 15 m);
  // station 4 is ~8.4 m to the left and station 5 40 m ahead: both out.
  EXPECT_EQ(w.active_zone.errors.count, 10u);
  EXPECT_NEAR(*w.active_zone.errors.median_m, 0.055, kRounding);
  EXPECT_NEAR(*w.active_zone.errors.p95_m, 0.0955, kRounding);  // h = 8.55: 0.09 + 0.55 * 0.01
  EXPECT_NEAR(*w.active_zone.errors.rmse_m, 0.01 * std::sqrt(38.5), kRounding);
  // The degenerate output at 1.5 s has truth (|y| = 5.58 m there: out of the zone), so the
  // zone's outputs are the 10 poses of station 2, one of them ambiguous.
  EXPECT_EQ(w.active_zone.outputs, 10u);
  EXPECT_NEAR(*w.active_zone.ambiguous_share, 1.0 / 10.0, kRounding);
  // The same membership recomputed from the analytic trajectories:
  std::size_t zone_outputs = 0, zone_links = 0;
  for (const auto& p : planned_poses()) {
    if (p.method != "window" || p.neighbour == 3 || p.t > 2.0) continue;
    const auto rel = true_relative(p.t, p.neighbour);
    if (rel.norm() <= o.active_zone_range_m && std::abs(rel.y()) <= o.active_zone_half_width_m()) ++zone_outputs;
  }
  EXPECT_EQ(zone_outputs, w.active_zone.outputs);
  for (int k = 0; k < 20; ++k) {
    const auto rel = true_relative(0.1 * k);
    if (rel.norm() <= 30.0 && std::abs(rel.y()) <= 5.25) ++zone_links;
  }
  EXPECT_EQ(zone_links, 15u);  // by hand: |y| = 4.80 m at 1.4 s, 5.58 m at 1.5 s
  EXPECT_EQ(*r.active_zone_link_instants, 15u);
  EXPECT_NEAR(*w.active_zone.coverage, 11.0 / 15.0, kRounding);
}

TEST(Evaluate, BinsErrorsByTrueRangeInFiveMetreSteps) {
  const RunResult r = evaluate_run(fixture_run(false), fixture_options());
  const MethodResult& w = method(r, "window");
  ASSERT_EQ(w.by_range.size(), 9u);  // the farthest pose is 40 m away: bins up to [40, 45)
  EXPECT_EQ(w.by_range[1].errors.count, 2u);   // station 4 at 9.43 m
  EXPECT_EQ(w.by_range[2].errors.count, 10u);  // station 2 at 10.4 .. 14.9 m
  EXPECT_EQ(w.by_range[8].errors.count, 1u);   // station 5 at 40 m
  EXPECT_NEAR(*w.by_range[1].errors.median_m, 0.5, kRounding);
  EXPECT_NEAR(*w.by_range[2].errors.median_m, 0.055, kRounding);
  EXPECT_EQ(w.by_range[2].from_m, 10.0);
  EXPECT_EQ(w.by_range[2].to_m, 15.0);
  const MethodResult& g = method(r, "gnss_diff");
  EXPECT_EQ(g.by_range[2].errors.count, 3u);  // 11.7, 13.2, 14.6 m
  EXPECT_EQ(g.by_range[3].errors.count, 1u);  // 16.1 m
}

TEST(Evaluate, ReportsBoundCandidateAndConsistencyWhenTheColumnsExist) {
  RunInput run = fixture_run(false);
  // Offsets (0.03, 0.04) -> error 0.05 m; bounds 0.1 and 0.025 m; covariances diag(0.0009, 0.0016)
  // and, too small for that error, diag(0.0001, 0.0004).
  const Eigen::Vector2d a = true_relative(0.35) + Eigen::Vector2d(0.03, 0.04);
  const Eigen::Vector2d b = true_relative(0.45) + Eigen::Vector2d(0.03, 0.04);
  std::ostringstream csv;
  csv << "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status,"
         "cov_xx,cov_xy,cov_yy,crlb_m,candidate_correct\n"
      << "0.35,1,2," << test::num(a.x()) << "," << test::num(a.y()) << ",0,1,window,ok,0.0009,0,0.0016,0.1,1\n"
      << "0.45,1,2," << test::num(b.x()) << "," << test::num(b.y()) << ",0,1,window,ok,0.0001,0,0.0004,0.025,0\n";
  std::istringstream in(csv.str());
  run.poses = read_poses(in, "poses.csv");
  ASSERT_TRUE(run.poses.errors.empty());
  const RunResult result = evaluate_run(run, fixture_options());  // kept: method() refers into it
  const MethodResult& w = method(result, "window");
  EXPECT_NEAR(*w.all.crlb_m, 0.0625, kRounding);           // median of 0.1 and 0.025
  EXPECT_NEAR(*w.all.error_over_crlb, 1.25, kRounding);    // median of 0.5 and 2
  EXPECT_NEAR(*w.all.candidate_correct_share, 0.5, kRounding);
  // 0.03^2 / 0.0009 + 0.04^2 / 0.0016 = 1 + 1 and 0.03^2 / 0.0001 + 0.04^2 / 0.0004 = 9 + 4; the
  // offsets' rounding in the 10 m coordinates (~1e-15 m) over a 0.01 m sigma enters
  // squared-relative: 1e-9 is ample.
  constexpr double kNeesRounding = 1e-9;
  EXPECT_NEAR(*w.all.nees_mean, (2.0 + 13.0) / 2.0, kNeesRounding);
  // 2 lies inside the 95 % ellipse (5.99), 13 outside.
  EXPECT_NEAR(*w.all.nees_over_95_share, 0.5, kRounding);
}

TEST(ReportJson, HasTheRequiredKeysInAStableOrderAndNullsInsteadOfNaN) {
  Report report = evaluate({fixture_run(false)}, fixture_options());
  const std::string text = report_json(report);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  const auto j = nlohmann::ordered_json::parse(text);
  const auto& methods = j.at("scenarios").at("known").at("single").at("methods");
  ASSERT_EQ(methods.size(), 2u);
  EXPECT_EQ(methods.begin().key(), "window");
  const auto& w = methods.at("window");
  const std::vector<std::string> first = {"count", "coverage", "median_m", "p95_m", "rmse_m"};
  auto it = w.begin();
  for (const auto& k : first) {
    ASSERT_NE(it, w.end());
    EXPECT_EQ(it.key(), k);
    ++it;
  }
  EXPECT_EQ(w.at("count").get<int>(), 13);
  EXPECT_TRUE(w.at("coverage").is_null());
  EXPECT_NEAR(w.at("median_m").get<double>(), 0.07, kRounding);
  EXPECT_NEAR(w.at("p95_m").get<double>(), 0.58, kRounding);
  EXPECT_TRUE(w.at("crlb_m").is_null());
  EXPECT_TRUE(w.at("error_vs_range").at(0).at("median_m").is_null());  // empty bin [0, 5)
  EXPECT_EQ(w.at("active_zone").at("count").get<int>(), 10);
  EXPECT_EQ(j.at("scenarios").at("known").at("single").at("inputs").at("unmatched_poses").get<int>(), 2);
  EXPECT_EQ(report_json(report), text);  // deterministic
}

TEST(Evaluate, GroupsSeveralScenariosAndFleetsIntoOneReport) {
  std::vector<RunInput> runs;
  for (const char* scenario : {"urban", "highway"})
    for (const char* fleet : {"single", "multiface"}) {
      RunInput r = fixture_run(true);
      r.scenario = scenario;
      r.fleet = fleet;
      r.plot_dir = std::string(scenario) + "/" + fleet;
      runs.push_back(std::move(r));
    }
  const Report report = evaluate(runs, fixture_options());
  const auto j = nlohmann::ordered_json::parse(report_json(report));
  const auto& s = j.at("scenarios");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.begin().key(), "urban");  // the caller's order
  for (const char* scenario : {"urban", "highway"})
    for (const char* fleet : {"single", "multiface"})
      EXPECT_NEAR(s.at(scenario).at(fleet).at("methods").at("window").at("coverage").get<double>(), 0.55, kRounding);
  const std::string md = report_markdown(report);
  EXPECT_NE(md.find("## highway / multiface"), std::string::npos);

  runs.push_back(fixture_run(false));
  runs.back().scenario = "urban";
  runs.back().fleet = "single";
  EXPECT_THROW(evaluate(runs, fixture_options()), std::invalid_argument);
}

TEST(Evaluate, RejectsInvalidOptionsNamingTheField) {
  Options o;
  o.coverage_window_s = -1.0;
  try {
    evaluate({fixture_run(false)}, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coverage_window_s"), std::string::npos);
  }
}

TEST(WriteReport, WritesJsonMarkdownAndPngsIntoEachRunsDirectory) {
  test::ScratchDir dir;
  std::vector<RunInput> runs;
  for (const char* fleet : {"single", "multiface"}) {
    RunInput r = fixture_run(true);
    r.scenario = "urban";
    r.fleet = fleet;
    r.plot_dir = std::string("urban/") + fleet;
    runs.push_back(std::move(r));
  }
  const auto written = write_report(evaluate(runs, fixture_options()), dir.root().string());
  EXPECT_TRUE(std::filesystem::exists(written.report_json));
  EXPECT_TRUE(std::filesystem::exists(written.report_md));
  if (gnuplot_png_terminal().empty()) GTEST_SKIP() << "gnuplot not installed";
  EXPECT_TRUE(written.warnings.empty()) << written.warnings.front();
  ASSERT_EQ(written.plots.size(), 6u);
  for (const auto& png : written.plots) {
    const std::string head = test::slurp(png).substr(0, 8);
    EXPECT_EQ(head, "\x89PNG\r\n\x1a\n") << png;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path("urban/multiface/top_view.png")));
  EXPECT_TRUE(std::filesystem::exists(dir.path("urban/single/plot_data/plots.gp")));
}

}  // namespace
}  // namespace evaluate_test
}  // namespace v2vlp::evaluation
