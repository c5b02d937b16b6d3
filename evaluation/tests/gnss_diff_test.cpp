// The gnss_diff baseline on the known trajectories of fixture.hpp with GNSS errors known in
// closed form: outputs at the thinned link instants, estimates and errors worked out by hand,
// coverage, the instants without a fix or heading, and the report's text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "fixture.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/report.hpp"

namespace v2vlp::evaluation {
namespace gnss_diff_test {  // the file's own names: test files share unity batches
namespace {

using test::method;

using test::true_relative;

// Fixes and truth go through round-trip CSV and one rotation of 10-20 m coordinates: a few ulps.
constexpr double kRounding = 1e-12;
// Output times are link instants, multiples of 0.01 s written with round-trip precision.
constexpr double kTimeMatch = 1e-9;

// The window poses only (a method of its own beside gnss_diff), the fixture's truth, and the
// GNSS and links of the gnss_diff tests.
RunInput gnss_run() {
  RunInput run;
  run.scenario = "known";
  run.fleet = "single";
  std::vector<test::PlannedPose> window;
  for (const auto& p : test::planned_poses())
    if (p.method == "window") window.push_back(p);
  std::istringstream poses(test::poses_csv(window)), truth(test::truth_csv()), links(test::gnss_links_csv()),
      gnss(test::gnss_csv());
  run.poses = read_poses(poses, "poses.csv");
  run.truth = read_truth(truth, "truth.csv");
  run.links = read_links(links, "links.csv");
  run.gnss = read_gnss(gnss, "gnss.csv");
  return run;
}

// Pose times are multiples of 0.1 s and link instants of 0.01 s: a window of 0.075 s keeps
// every distance between them (a multiple of 0.01 s) clear of the threshold.
Options gnss_options() {
  Options o;
  o.coverage_window_s = 0.075;
  return o;
}

double hand_error(double t) { return std::sqrt(5.0 * (1.0 + t * t)); }

TEST(GnssDiff, IsTheNeighboursFixMinusTheEgosInTheEgoFrameOfItsTrueHeading) {
  const RunResult r = evaluate_run(gnss_run(), gnss_options());
  EXPECT_TRUE(r.rejected.empty());
  // Thinned to 10 Hz per pair: (1, 2) at 0.0 .. 1.0 s and 2.5 s (12), (1, 4) at 0.0 .. 0.3 s (4).
  EXPECT_EQ(r.gnss_diff_instants, 16u);
  EXPECT_EQ(r.gnss_diff_without_fix, 5u);      // (1, 2) at 0.5 .. 0.9 s: the ego's gap
  EXPECT_EQ(r.gnss_diff_without_heading, 1u);  // (1, 2) at 2.5 s: no truth of the ego there
  const std::set<double> expected_12 = {0.0, 0.1, 0.2, 0.3, 0.4, 1.0}, expected_14 = {0.0, 0.1, 0.2, 0.3};
  std::size_t seen_12 = 0, seen_14 = 0;
  for (const MatchedPose& mp : r.matched) {
    if (mp.method != "gnss_diff") continue;
    SCOPED_TRACE("neighbour " + std::to_string(mp.neighbour) + " t=" + std::to_string(mp.time_s));
    const std::set<double>& expected = mp.neighbour == 2 ? expected_12 : expected_14;
    const bool on_grid = std::any_of(expected.begin(), expected.end(),
                                     [&](double t) { return std::abs(t - mp.time_s) < kTimeMatch; });
    EXPECT_TRUE(on_grid);
    (mp.neighbour == 2 ? seen_12 : seen_14)++;
    ASSERT_TRUE(mp.has_position);
    // By hand: the world difference is off by d = e_nb - e_ego; the ego's true heading turns
    // the true difference into true_relative and d into R(yaw)^T d.
    const double t = mp.time_s;
    const Eigen::Vector2d d = test::gnss_error(mp.neighbour, t) - test::gnss_error(1, t);
    const double yaw = heading_deg_to_yaw(test::ego_heading_deg(t));
    const Eigen::Vector2d d_body(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(), -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
    EXPECT_NEAR((mp.estimate - (true_relative(t, mp.neighbour) + d_body)).norm(), 0.0, kRounding);
    EXPECT_NEAR(mp.error_m, hand_error(t), kRounding);
    EXPECT_EQ(mp.status, "ok");
  }
  EXPECT_EQ(seen_12, expected_12.size());
  EXPECT_EQ(seen_14, expected_14.size());
}

TEST(GnssDiff, StatisticsAndCoverageMatchTheHandComputedValues) {
  const RunResult r = evaluate_run(gnss_run(), gnss_options());
  ASSERT_EQ(r.methods.size(), 2u);
  EXPECT_EQ(r.methods[0].method, "window");
  EXPECT_EQ(r.methods[1].method, "gnss_diff");  // the report's order: the baseline last
  const MethodResult& g = method(r, "gnss_diff");
  EXPECT_EQ(g.rows, 10u);
  EXPECT_EQ(g.all.errors.count, 10u);
  // Errors sqrt(5 (1 + t^2)) at t = 0, 0.1, 0.2, 0.3, 0.4, 1.0 (pair 1-2) and 0, 0.1, 0.2,
  // 0.3 (pair 1-4): sorted by t (0, 0, 0.1, 0.1, 0.2, 0.2, ...), the 5th and 6th are both t = 0.2.
  EXPECT_NEAR(*g.all.errors.median_m, hand_error(0.2), kRounding);
  const double sum_sq = 5.0 * (10.0 + 2 * (0.01 + 0.04 + 0.09) + 0.16 + 1.0);
  EXPECT_NEAR(*g.all.errors.rmse_m, std::sqrt(sum_sq / 10.0), kRounding);
  EXPECT_NEAR(*g.all.ambiguous_share, 0.0, kRounding);
  EXPECT_FALSE(g.all.crlb_m || g.all.candidate_correct_share || g.all.nees_mean);
  // Link instants: 101 + 1 of (1, 2), 31 of (1, 4) (the duplicate once) = 133. Covered within
  // 0.075 s of an output: (1, 2) at 0.00 .. 0.47 s (48) and 0.93 .. 1.00 s (8), (1, 4) all 31.
  ASSERT_TRUE(r.link_instants);
  EXPECT_EQ(*r.link_instants, 133u);
  EXPECT_EQ(*g.all.covered_link_instants, 87u);
  EXPECT_NEAR(*g.all.coverage, 87.0 / 133.0, kRounding);
}

TEST(GnssDiff, AppearsInReportJsonAndTheMarkdownSaysItGetsTheHeadingForFree) {
  const Report report = evaluate({gnss_run()}, gnss_options());
  const auto j = nlohmann::ordered_json::parse(report_json(report));
  const auto& run = j.at("scenarios").at("known").at("single");
  EXPECT_EQ(run.at("methods").at("gnss_diff").at("count").get<int>(), 10);
  EXPECT_EQ(run.at("inputs").at("gnss").get<std::string>(), "gnss.csv");
  EXPECT_EQ(run.at("inputs").at("gnss_diff_instants").get<int>(), 16);
  EXPECT_EQ(run.at("inputs").at("gnss_diff_without_fix").get<int>(), 5);
  EXPECT_NE(j.at("definitions").at("gnss_diff").get<std::string>().find("TRUE heading"), std::string::npos);
  EXPECT_NEAR(j.at("settings").at("gnss_diff_period_s").get<double>(), 0.1, kRounding);
  const std::string md = report_markdown(report);
  EXPECT_NE(md.find("Method gnss_diff:"), std::string::npos) << md;
  EXPECT_NE(md.find("gets the heading for free"), std::string::npos) << md;
  EXPECT_NE(md.find("| gnss_diff | 10 |"), std::string::npos) << md;
  // Without gnss.csv the inputs say so and the markdown has no gnss_diff description.
  RunInput plain = gnss_run();
  plain.gnss.reset();
  const Report without = evaluate({plain}, gnss_options());
  EXPECT_TRUE(nlohmann::json::parse(report_json(without))["scenarios"]["known"]["single"]["inputs"]["gnss"].is_null());
  EXPECT_EQ(report_markdown(without).find("Method gnss_diff"), std::string::npos);
}

TEST(GnssDiff, CarriesMalformedGnssRowsIntoTheRejectedAndKeepsTheRest) {
  RunInput run = gnss_run();
  std::istringstream gnss(test::gnss_csv() + "0.1,2,oops,1\n");
  run.gnss = read_gnss(gnss, "gnss.csv");
  const RunResult r = evaluate_run(run, gnss_options());
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_NE(r.rejected[0].find("gnss.csv:"), std::string::npos) << r.rejected[0];
  EXPECT_NE(r.rejected[0].find("field 'east_m'"), std::string::npos) << r.rejected[0];
  EXPECT_EQ(method(r, "gnss_diff").all.errors.count, 10u);
}

TEST(GnssDiff, NeedsLinksAndReplacesTheGnssDiffRowsOfPosesCsvByItsOwn) {
  RunInput no_links = gnss_run();
  no_links.links.reset();
  try {
    evaluate_run(no_links, gnss_options());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("links.csv"), std::string::npos) << e.what();
  }
  // A poses.csv that already holds gnss_diff rows (as the demo writes it): with gnss.csv they
  // are replaced by the outputs computed from it, counted, and the baseline is what it is
  // without them.
  const RunResult alone = evaluate_run(gnss_run(), gnss_options());
  RunInput twice = gnss_run();
  const auto planned = test::planned_poses();
  std::istringstream poses(test::poses_csv(planned));
  twice.poses = read_poses(poses, "poses.csv");
  const auto recorded = static_cast<std::size_t>(std::count_if(
      twice.poses.rows.begin(), twice.poses.rows.end(), [](const PoseRow& p) { return p.method == "gnss_diff"; }));
  ASSERT_GT(recorded, 0u) << "the fixture's poses.csv has gnss_diff rows";
  const RunResult r = evaluate_run(twice, gnss_options());
  EXPECT_EQ(r.gnss_diff_recorded_replaced, recorded);
  EXPECT_EQ(alone.gnss_diff_recorded_replaced, 0u);
  const MethodResult& g = method(r, "gnss_diff");
  const MethodResult& g_alone = method(alone, "gnss_diff");
  EXPECT_EQ(g.rows, g_alone.rows);
  EXPECT_EQ(g.all.errors.count, g_alone.all.errors.count);
  ASSERT_TRUE(g.all.errors.median_m && g_alone.all.errors.median_m);
  EXPECT_DOUBLE_EQ(*g.all.errors.median_m, *g_alone.all.errors.median_m);
  EXPECT_EQ(r.gnss_diff_poses.size(), g_alone.rows);
  // Without gnss.csv the recorded rows are evaluated as they are.
  RunInput recorded_only = twice;
  recorded_only.gnss.reset();
  EXPECT_EQ(method(evaluate_run(recorded_only, gnss_options()), "gnss_diff").rows, recorded);
  Options o;
  o.gnss_diff_period_s = 0.0;
  EXPECT_THROW(evaluate_run(gnss_run(), o), std::invalid_argument);
}

}  // namespace
}  // namespace gnss_diff_test
}  // namespace v2vlp::evaluation
