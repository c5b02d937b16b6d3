// The near slice (true range <= near_range_m) and issue 6's targets check: membership of
// poses and link instants just inside and just outside 10 m, the slice's statistics worked out
// by hand, and the verdicts of check_targets on runs whose figures are set by hand.
#include "v2vlp/evaluation/targets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fixture.hpp"
#include "v2vlp/evaluation/report.hpp"

namespace v2vlp::evaluation {
namespace targets_test {  // the file's own names: test files share unity batches
namespace {

using test::method;

// Hand-computed statistics of 0.01 m-scale errors through CSV and a 10 m rotation: a few ulps.
constexpr double kRounding = 1e-12;
// Pose times 0.05 + 0.1 k against link instants 0.1 k: 0.05 s apart, or >= 0.15 s for the
// last of each pair: a 0.08 s window keeps both clear of the threshold.
constexpr double kCoverageWindowS = 0.08;
// A ratio of two CSV-rounded errors (1e-15 m on 0.01 m): relative rounding of about 1e-13.
constexpr double kRatioRounding = 1e-9;

// The ego (station 1) stands at the origin facing north (heading 0: body x = north, y = west);
// the neighbours stand still (east, north):
//  - 21 at (0, 9.99): 9.99 m ahead, 1 cm inside 10 m;
//  - 22 at (0, 10.01): 1 cm outside;
//  - 23 at (-7, 7): 7 m ahead and 7 m to the left, 9.90 m: near, but outside the active zone
//    (|y| = 7 > 5.25 m): the near slice is a range, not a lane band;
//  - 24 at (0, 25): in the active zone, not near.
struct Station {
  std::uint32_t id;
  double east, north;
};
const Station kStations[] = {{21, 0.0, 9.99}, {22, 0.0, 10.01}, {23, -7.0, 7.0}, {24, 0.0, 25.0}};

Eigen::Vector2d body(std::uint32_t id) {  // the station's centre in the ego's body frame
  for (const Station& s : kStations)
    if (s.id == id) return {s.north, -s.east};
  throw std::runtime_error("unknown station");
}

std::string truth_csv() {
  std::ostringstream s;
  s << "time_s,station_id,east_m,north_m,heading_deg\n";
  for (int k = 0; k <= 20; ++k) {
    s << test::num(0.1 * k) << ",1,0,0,0\n";
    for (const Station& st : kStations)
      s << test::num(0.1 * k) << "," << st.id << "," << test::num(st.east) << "," << test::num(st.north) << ",0\n";
  }
  return s.str();
}

struct Planned {
  double t;
  std::uint32_t neighbour;
  double error;  // along the body x axis [m]
  double crlb;
  int candidate_correct;
};

// window: station 21 at t = 0.05 .. 0.45 s with errors 0.01 .. 0.05 m (bound 0.01 m, the last
// candidate wrong); station 23 at 0.55 and 0.75 s with 0.2 and 0.3 m (bound 0.1 m); station 22
// five times with 0.5 m, station 24 twice with 1 m (both wrong candidates, outside the slice).
std::vector<Planned> planned() {
  std::vector<Planned> p;
  for (int k = 0; k < 5; ++k) p.push_back({0.05 + 0.1 * k, 21, 0.01 * (k + 1), 0.01, k == 4 ? 0 : 1});
  p.push_back({0.55, 23, 0.2, 0.1, 1});
  p.push_back({0.75, 23, 0.3, 0.1, 1});
  for (int k = 0; k < 5; ++k) p.push_back({0.05 + 0.1 * k, 22, 0.5, 0.2, 0});
  p.push_back({0.35, 24, 1.0, 0.5, 0});
  p.push_back({0.65, 24, 1.0, 0.5, 0});
  return p;
}

std::string poses_csv() {
  std::ostringstream s;
  s << "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status,"
       "crlb_m,candidate_correct\n";
  for (const Planned& p : planned()) {
    const Eigen::Vector2d est = body(p.neighbour) + Eigen::Vector2d(p.error, 0.0);
    s << test::num(p.t) << ",1," << p.neighbour << "," << test::num(est.x()) << "," << test::num(est.y()) << ",0,"
      << test::num(est.norm()) << ",window,ok," << test::num(p.crlb) << "," << p.candidate_correct << "\n";
  }
  return s.str();
}

// Link instants every 0.1 s: pairs (1, 21) and (1, 22) over [0, 0.9] s, (1, 23) over [0.5, 0.9] s.
std::string links_csv() {
  std::ostringstream s;
  s << "time_s,ego_station_id,neighbour_station_id\n";
  for (int k = 0; k < 10; ++k) s << test::num(0.1 * k) << ",1,21\n" << test::num(0.1 * k) << ",1,22\n";
  for (int k = 5; k < 10; ++k) s << test::num(0.1 * k) << ",1,23\n";
  return s.str();
}

RunInput near_run() {
  RunInput run;
  run.scenario = "urban";
  run.fleet = "single";
  std::istringstream poses(poses_csv()), truth(truth_csv()), links(links_csv());
  run.poses = read_poses(poses, "poses.csv");
  run.truth = read_truth(truth, "truth.csv");
  run.links = read_links(links, "links.csv");
  return run;
}

Options near_options() {
  Options o;
  o.coverage_window_s = kCoverageWindowS;
  return o;
}

const Target& target(const TargetsCheck& c, const std::string& name) {
  for (const auto& t : c.targets)
    if (t.name == name) return t;
  throw std::runtime_error("no target " + name);
}

TEST(NearSlice, KeepsPosesWithinTenMetresOfTheTruthAndDropsThoseJustOutside) {
  ASSERT_TRUE(near_run().poses.errors.empty());
  const RunResult r = evaluate_run(near_run(), near_options());
  ASSERT_TRUE(r.rejected.empty());
  std::size_t near = 0;
  for (const MatchedPose& mp : r.matched) {
    SCOPED_TRACE(mp.neighbour);
    const bool expected = mp.neighbour == 21 || mp.neighbour == 23;  // 9.99 m and 9.90 m; not 10.01 m, 25 m
    EXPECT_EQ(mp.near, expected);
    EXPECT_EQ(mp.in_active_zone, mp.neighbour != 23);  // 23 is 7 m to the left
    near += mp.near;
  }
  EXPECT_EQ(near, 7u);
}

TEST(NearSlice, StatisticsAreThoseOfTheSevenPosesInside) {
  const RunResult r = evaluate_run(near_run(), near_options());
  const SubsetStats& n = method(r, "window").near;
  // errors 0.01, 0.02, 0.03, 0.04, 0.05, 0.2, 0.3: median the 4th = 0.04;
  // p95: h = 6 * 0.95 = 5.7 -> 0.2 + 0.7 * 0.1 = 0.27; RMSE sqrt(0.1355 / 7).
  EXPECT_EQ(n.outputs, 7u);
  EXPECT_EQ(n.errors.count, 7u);
  EXPECT_NEAR(*n.errors.median_m, 0.04, kRounding);
  EXPECT_NEAR(*n.errors.p95_m, 0.27, kRounding);
  EXPECT_NEAR(*n.errors.rmse_m, std::sqrt(0.1355 / 7.0), kRounding);
  // Bounds 0.01 (5x) and 0.1 (2x): median 0.01; error / bound 1, 2, 3, 4, 5, 2, 3: median 3;
  // candidates: 6 of 7 correct (the wrong ones at 10.01 m and 25 m do not count here).
  EXPECT_NEAR(*n.crlb_m, 0.01, kRounding);
  EXPECT_NEAR(*n.error_over_crlb, 3.0, kRatioRounding);
  EXPECT_NEAR(*n.candidate_correct_share, 6.0 / 7.0, kRounding);
  EXPECT_NEAR(*n.ambiguous_share, 0.0, kRounding);
  // The whole method for contrast: 14 poses, candidates 6 of 14.
  EXPECT_EQ(method(r, "window").all.errors.count, 14u);
  EXPECT_NEAR(*method(r, "window").all.candidate_correct_share, 6.0 / 14.0, kRounding);
}

TEST(NearSlice, CoverageCountsOnlyTheLinkInstantsWithinTenMetres) {
  const RunResult r = evaluate_run(near_run(), near_options());
  ASSERT_TRUE(r.near_link_instants);
  EXPECT_EQ(*r.link_instants, 25u);
  EXPECT_EQ(*r.near_link_instants, 15u);  // 10 of station 21, 5 of 23; none of 22 at 10.01 m
  // Poses at 0.05 .. 0.45 s cover 21's instants 0.0 .. 0.5 s (6); those at 0.55 and 0.75 s
  // cover 23's 0.5, 0.6, 0.7, 0.8 s (4): 10 of 15.
  const SubsetStats& n = method(r, "window").near;
  EXPECT_EQ(*n.link_instants, 15u);
  EXPECT_EQ(*n.covered_link_instants, 10u);
  EXPECT_NEAR(*n.coverage, 10.0 / 15.0, kRounding);
}

TEST(NearSlice, FollowsTheNearRangeOption) {
  Options o = near_options();
  o.near_range_m = 10.02;  // now 22 at 10.01 m is inside, 24 at 25 m still out
  const RunResult r = evaluate_run(near_run(), o);
  EXPECT_EQ(method(r, "window").near.errors.count, 12u);
  EXPECT_EQ(*r.near_link_instants, 25u);
}

TEST(NearSlice, RejectsANearRangeThatIsNotPositiveNamingTheField) {
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    Options o;
    o.near_range_m = bad;
    try {
      o.validate();
      ADD_FAILURE() << "no exception for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("near_range_m"), std::string::npos) << e.what();
    }
  }
}

TEST(NearSlice, IsInReportJsonAndAsASecondTableInReportMd) {
  const Report report = evaluate({near_run()}, near_options());
  const auto j = nlohmann::ordered_json::parse(report_json(report));
  EXPECT_FALSE(j.contains("targets"));  // only when the caller checks targets
  EXPECT_NEAR(j.at("settings").at("near_range_m").get<double>(), 10.0, kRounding);
  EXPECT_TRUE(j.at("definitions").contains("near"));
  const auto& run = j.at("scenarios").at("urban").at("single");
  EXPECT_EQ(run.at("inputs").at("near_link_instants").get<int>(), 15);
  const auto& w = run.at("methods").at("window");
  // `near` comes right after `active_zone`.
  auto it = w.find("active_zone");
  ASSERT_NE(it, w.end());
  ++it;
  ASSERT_NE(it, w.end());
  EXPECT_EQ(it.key(), "near");
  EXPECT_EQ(w.at("near").at("count").get<int>(), 7);
  EXPECT_NEAR(w.at("near").at("median_m").get<double>(), 0.04, kRounding);
  EXPECT_NEAR(w.at("near").at("candidate_correct_share").get<double>(), 6.0 / 7.0, kRounding);
  const std::string md = report_markdown(report);
  EXPECT_NE(md.find("Within 10 m (the targets' slice)"), std::string::npos) << md;
  EXPECT_NE(md.find("| window | 7 | 0.667 | 0.040 | 0.270 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("## Targets"), std::string::npos);
}

TEST(Targets, OfAnEvaluatedRunPassesTheAccuracyAndFailsCoverageAndCandidates) {
  const Options o = near_options();
  const RunResult r = evaluate_run(near_run(), o);
  const TargetsCheck c = check_targets(r, Lighting::night, o);
  ASSERT_EQ(c.targets.size(), 6u);
  EXPECT_EQ(target(c, "coverage").verdict, Verdict::fail);  // 10 / 15 < 0.8
  EXPECT_NEAR(*target(c, "coverage").value, 10.0 / 15.0, kRounding);
  EXPECT_EQ(target(c, "median_m").verdict, Verdict::pass);  // 0.04 <= 0.10
  EXPECT_EQ(target(c, "p95_m").verdict, Verdict::pass);     // 0.27 <= 0.30
  // No two-sample method and no gnss_diff in this run: the ratios are not measured.
  EXPECT_EQ(target(c, "median_ratio_two_sample").verdict, Verdict::not_measured);
  EXPECT_FALSE(target(c, "median_ratio_two_sample").value);
  EXPECT_EQ(target(c, "median_ratio_gnss_diff").verdict, Verdict::not_measured);
  EXPECT_EQ(target(c, "candidate_correct_share").verdict, Verdict::fail);  // 6 / 7 < 0.99
  EXPECT_EQ(c.passed(), 2u);
  EXPECT_EQ(c.failed(), 2u);
  EXPECT_EQ(c.not_measured(), 2u);
}

// A run whose near figures are set directly: method -> (count, median, p95).
MethodResult near_method(const std::string& name, std::size_t count, double median, double p95) {
  MethodResult m;
  m.method = name;
  m.near.outputs = count;
  m.near.errors.count = count;
  m.near.errors.median_m = median;
  m.near.errors.p95_m = p95;
  return m;
}

RunResult single_run() {
  RunResult r;
  r.scenario = "urban";
  r.fleet = "single";
  r.link_instants = 40;
  r.near_link_instants = 20;
  MethodResult w = near_method("window", 30, 0.08, 0.31);
  w.near.link_instants = 20;
  w.near.covered_link_instants = 17;
  w.near.coverage = 17.0 / 20.0;
  w.near.candidate_correct_share = 0.995;
  r.methods.push_back(w);
  r.methods.push_back(near_method("rx_rotation", kMinComparisonPoses - 1, 0.10, 0.5));  // too few to compare
  r.methods.push_back(near_method("both_rotation", 40, 0.50, 1.5));
  r.methods.push_back(near_method("range_change", 12, 0.30, 0.9));  // the best with enough poses
  r.methods.push_back(near_method("gnss_diff", 30, 0.70, 2.0));
  return r;
}

TEST(Targets, SingleFleetAtNightHasSixTargetsWithTheHandVerdicts) {
  const TargetsCheck c = check_targets(single_run(), Lighting::night, Options{});
  ASSERT_EQ(c.targets.size(), 6u);
  EXPECT_EQ(c.method, "window");
  EXPECT_EQ(target(c, "coverage").verdict, Verdict::pass);  // 0.85 >= 0.8
  EXPECT_EQ(target(c, "median_m").verdict, Verdict::pass);  // 0.08 <= 0.10
  EXPECT_EQ(target(c, "p95_m").verdict, Verdict::fail);     // 0.31 > 0.30
  const Target& two = target(c, "median_ratio_two_sample");
  EXPECT_EQ(two.verdict, Verdict::pass);  // range_change: 0.30 / 0.08 = 3.75 >= 3
  EXPECT_NEAR(*two.value, 3.75, kRounding);
  EXPECT_NE(two.detail.find("range_change"), std::string::npos) << two.detail;
  const Target& gnss = target(c, "median_ratio_gnss_diff");
  EXPECT_EQ(gnss.verdict, Verdict::fail);  // 0.70 / 0.08 = 8.75 < 10
  EXPECT_NEAR(*gnss.value, 8.75, kRounding);
  EXPECT_EQ(target(c, "candidate_correct_share").verdict, Verdict::pass);  // 0.995 >= 0.99
}

TEST(Targets, ATwoSampleMethodWithTenNearPosesIsComparedAndWithNineIsNot) {
  RunResult r = single_run();
  for (auto& m : r.methods)
    if (m.method == "rx_rotation") m.near.errors.count = kMinComparisonPoses;
  const Target t = target(check_targets(r, Lighting::night, Options{}), "median_ratio_two_sample");
  EXPECT_EQ(t.verdict, Verdict::fail);  // rx_rotation now counts: 0.10 / 0.08 = 1.25 < 3
  EXPECT_NEAR(*t.value, 1.25, kRounding);
  EXPECT_NE(t.detail.find("rx_rotation"), std::string::npos) << t.detail;
}

TEST(Targets, ARunWithoutTwoSamplePosesLeavesTheRatioNotMeasured) {
  RunResult r = single_run();
  std::vector<MethodResult> kept;
  for (auto& m : r.methods)
    if (m.method == "window" || m.method == "gnss_diff") kept.push_back(m);
  // A two-sample method with outputs but none in the slice is no comparison either.
  kept.push_back(near_method("tx_rotation", 0, 0.0, 0.0));
  kept.back().near.errors.median_m.reset();
  kept.back().near.errors.p95_m.reset();
  r.methods = kept;
  const TargetsCheck c = check_targets(r, Lighting::night, Options{});
  const Target& two = target(c, "median_ratio_two_sample");
  EXPECT_EQ(two.verdict, Verdict::not_measured);
  EXPECT_FALSE(two.value);
  EXPECT_NE(two.detail.find("two-sample"), std::string::npos) << two.detail;
  EXPECT_EQ(target(c, "median_ratio_gnss_diff").verdict, Verdict::fail);  // still measured
}

TEST(Targets, ARunWithoutWindowPosesIsNotMeasuredExceptItsZeroCoverage) {
  RunResult r = single_run();
  r.methods.erase(r.methods.begin());  // no window outputs at all
  const TargetsCheck c = check_targets(r, Lighting::night, Options{});
  EXPECT_EQ(target(c, "coverage").verdict, Verdict::fail);  // 0 of 20 link instants
  EXPECT_NEAR(*target(c, "coverage").value, 0.0, kRounding);
  for (const char* name : {"median_m", "p95_m", "median_ratio_two_sample", "median_ratio_gnss_diff",
                           "candidate_correct_share"})
    EXPECT_EQ(target(c, name).verdict, Verdict::not_measured) << name;
  r.near_link_instants.reset();  // and without links.csv the coverage is unknown too
  EXPECT_EQ(target(check_targets(r, Lighting::night, Options{}), "coverage").verdict, Verdict::not_measured);
}

TEST(Targets, MultifaceAtNightHasTheTighterLimitsAndNoRatios) {
  RunResult r = single_run();
  r.fleet = "multiface";
  r.methods[0].near.errors.median_m = 0.02;  // exactly at the limit: a pass (<=)
  r.methods[0].near.errors.p95_m = 0.061;
  const TargetsCheck c = check_targets(r, Lighting::night, Options{});
  ASSERT_EQ(c.targets.size(), 4u);  // coverage, median, p95, candidate
  EXPECT_EQ(target(c, "median_m").verdict, Verdict::pass);
  EXPECT_NEAR(target(c, "median_m").threshold, 0.02, kRounding);
  EXPECT_EQ(target(c, "p95_m").verdict, Verdict::fail);
  EXPECT_NEAR(target(c, "p95_m").threshold, 0.06, kRounding);
  EXPECT_THROW(target(c, "median_ratio_two_sample"), std::runtime_error);
  // Outputs without any candidate_correct value: not measured, not a pass.
  r.methods[0].near.candidate_correct_share.reset();
  EXPECT_EQ(target(check_targets(r, Lighting::night, Options{}), "candidate_correct_share").verdict,
            Verdict::not_measured);
}

TEST(Targets, ByDayOnlyTheMultifaceMedianIsATarget) {
  RunResult r = single_run();
  r.fleet = "multiface";
  r.methods[0].near.errors.median_m = 0.04;
  const TargetsCheck day = check_targets(r, Lighting::day, Options{});
  ASSERT_EQ(day.targets.size(), 1u);
  EXPECT_EQ(day.targets[0].name, "median_m");
  EXPECT_NEAR(day.targets[0].threshold, 0.05, kRounding);
  EXPECT_EQ(day.targets[0].verdict, Verdict::pass);  // 0.04 <= 0.05 (it would fail the night's 0.02)
  EXPECT_TRUE(check_targets(single_run(), Lighting::day, Options{}).targets.empty());
  RunResult other = single_run();
  other.fleet = "quadrant";
  EXPECT_TRUE(check_targets(other, Lighting::night, Options{}).targets.empty());
}

TEST(Targets, IsWrittenAsATargetsArrayAndAMarkdownSection) {
  Report report;
  report.runs.push_back(single_run());
  const std::vector<TargetsCheck> checks = {check_targets(report.runs[0], Lighting::night, report.options)};
  const auto j = nlohmann::ordered_json::parse(report_json(report, &checks));
  ASSERT_TRUE(j.at("targets").is_array());
  ASSERT_EQ(j.at("targets").size(), 6u);
  const auto& p95 = j.at("targets").at(2);
  EXPECT_EQ(p95.at("target"), "p95_m");
  EXPECT_EQ(p95.at("fleet"), "single");
  EXPECT_EQ(p95.at("lighting"), "night");
  EXPECT_EQ(p95.at("comparison"), "<=");
  EXPECT_NEAR(p95.at("threshold").get<double>(), 0.30, kRounding);
  EXPECT_NEAR(p95.at("value").get<double>(), 0.31, kRounding);
  EXPECT_EQ(p95.at("verdict"), "fail");
  const std::string md = report_markdown(report, &checks);
  EXPECT_NE(md.find("## Targets (issue 6)"), std::string::npos) << md;
  EXPECT_NE(md.find("### urban / single (night)"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.310 | ≤ 0.300 | **fail** |"), std::string::npos) << md;
  EXPECT_NE(md.find("4 passed, 2 failed, 0 not measured."), std::string::npos) << md;
  // An empty list still writes both, saying there was nothing to check.
  const std::vector<TargetsCheck> none;
  EXPECT_TRUE(nlohmann::json::parse(report_json(report, &none)).at("targets").empty());
  EXPECT_NE(report_markdown(report, &none).find("No run to check"), std::string::npos);
}

}  // namespace
}  // namespace targets_test
}  // namespace v2vlp::evaluation
