// The fixed_lights method: each vehicle's own world position from the fixed lights (fixes.csv)
// against its true centre, over all fixes and over the lights' active zone (the light map's
// bounding box), with coverage over the truth instants. Every expected value below is worked
// out by hand from the known trajectories and offsets.
//
//  - station 7 drives east at 10 m/s along the lane at y = -3.5 m: centre (90 + 10 t, -3.5) m,
//    heading 90 deg; it enters the lights' zone (east >= 94.5 m) at t = 0.45 s;
//  - station 8 stands at (200, -1) m, east of the zone;
//  - truth every 0.1 s over [0, 2] s for both: 42 truth instants, 16 of them in the zone
//    (station 7 at t = 0.5 .. 2.0 s);
//  - the light map's lights span east 94.5 .. 150 m, north -7.5 .. 0.5 m.
// Station 7's position is linear in time, so interpolating the truth between samples is exact
// and any difference between an error and the offset put into its fix is the evaluation's fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fixture.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/plots.hpp"
#include "v2vlp/evaluation/report.hpp"
#include "v2vlp/evaluation/targets.hpp"
#include "v2vlp/localization/angles.hpp"

namespace v2vlp::evaluation {
namespace fixed_lights_eval_test {  // the file's own names: test files share unity batches
namespace {

using test::method;

using test::num;

// Positions of ~100 m carry 1.4e-14 m per ulp; the CSV round trip, the truth's interpolation
// and one subtraction cost a few ulps, far below this.
constexpr double kRounding = 1e-12;
// Shares are ratios of small exact counts: an ulp or two.
constexpr double kRatioRounding = 1e-12;
// A 0.01 m offset is the difference of two ~100 m coordinates, each known to an ulp of 100
// (1.4e-14 m): a relative error up to ~3e-12 in the offset, twice that in e^2 / C, so a few
// 1e-12 in NEES values of 1 and 4; 1e-10 leaves room and still catches any real mistake (a
// sigma taken for a variance changes the NEES by orders of magnitude).
constexpr double kNeesRounding = 1e-10;
// Fix times are 0.05 s from the nearest truth instants and 0.15 s from the next ones: a
// window of 0.08 s keeps both distances clear of the threshold.
constexpr double kCoverageWindowS = 0.08;
// Fix times are at least 0.1 s apart per station and round-trip the CSV exactly.
constexpr double kTimeMatch = 1e-9;

constexpr const char* kFixHeader = "time_s,station_id,east_m,north_m,cov_ee,cov_en,cov_nn,method,lights_used,status";

Eigen::Vector2d centre(std::uint32_t station, double t) {
  return station == 7 ? Eigen::Vector2d(90.0 + 10.0 * t, -3.5) : Eigen::Vector2d(200.0, -1.0);
}

std::string truth_csv() {
  std::ostringstream s;
  s << "time_s,station_id,east_m,north_m,heading_deg\n";
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    s << num(t) << ",7," << num(centre(7, t).x()) << "," << num(centre(7, t).y()) << ",90\n";
    s << num(t) << ",8,200,-1,0\n";
  }
  return s.str();
}

struct PlannedFix {
  double t;
  std::uint32_t station;
  double error;      // the offset's length [m]
  double direction;  // the offset's direction, counter-clockwise from east [rad]
  std::string cov;   // "cov_ee,cov_en,cov_nn" or ",," (none)
  bool in_zone;      // expected membership (unmatched fixes: false)
  bool matched;
};

// Outside the zone: two early fixes of station 7 (3 m, 2 m) and one of station 8 (1 m).
// Inside: five of station 7 (0.01 .. 0.05 m), the first two with covariances that make their
// NEES 1 and 4, the third with a singular covariance (no NEES). Unmatched: station 7 after the
// truth's end, and an unknown station 9.
std::vector<PlannedFix> planned_fixes() {
  const double east = 0.0, north = kPi / 2;
  return {
      {0.25, 7, 3.0, 0.4, ",,", false, true},
      {0.35, 7, 2.0, -2.0, ",,", false, true},
      {0.55, 7, 0.01, east, "0.0001,0,0.04", true, true},   // (0.01)^2 / 0.0001 = 1
      {0.65, 7, 0.02, north, "1,0,0.0001", true, true},     // (0.02)^2 / 0.0001 = 4
      {0.75, 7, 0.03, 1.0, "0,0,0", true, true},            // singular: no NEES
      {0.85, 7, 0.04, 2.5, ",,", true, true},
      {1.55, 7, 0.05, -0.7, ",,", true, true},
      {1.0, 8, 1.0, 3.0, ",,", false, true},
      {2.5, 7, 0.5, 0.0, ",,", false, false},  // after the truth's end (2 s)
      {1.0, 9, 0.5, 0.0, ",,", false, false},  // no truth for station 9
  };
}

std::string fixes_csv(const std::vector<PlannedFix>& fixes) {
  std::ostringstream s;
  s << kFixHeader << "\n";
  for (const PlannedFix& f : fixes) {
    const Eigen::Vector2d est = centre(f.station, f.t) + f.error * Eigen::Vector2d(std::cos(f.direction), std::sin(f.direction));
    s << num(f.t) << "," << f.station << "," << num(est.x()) << "," << num(est.y()) << "," << f.cov
      << ",fixed_lights,6,ok\n";
  }
  return s.str();
}

io::LightMap light_map() {
  io::LightMap m;
  m.source = "test.lights.json";
  const double xy[][2] = {{94.5, 0.5}, {150.0, 0.5}, {94.5, -7.5}, {150.0, -7.5}, {120.0, -7.5}};
  std::uint32_t id = kFirstInfrastructureStationId;
  for (const auto& p : xy) {
    FixedLight l;
    l.light_id = id++;
    l.position = Eigen::Vector3d(p[0], p[1], 5.0);
    m.lights.push_back(l);
  }
  return m;
}

RunInput fixes_run(bool with_lights = true) {
  RunInput run;
  run.scenario = "tunnel";
  run.fleet = "single";
  run.poses.source = "poses.csv";  // no relative poses in this run
  std::istringstream truth(truth_csv()), fixes(fixes_csv(planned_fixes()));
  run.truth = read_truth(truth, "truth.csv");
  run.fixes = read_fixes(fixes, "fixes.csv");
  if (with_lights) run.lights = light_map();
  return run;
}

Options options() {
  Options o;
  o.coverage_window_s = kCoverageWindowS;
  return o;
}

Table<FixRow> parse_fixes(const std::string& body, const std::string& header = kFixHeader) {
  std::istringstream in(header + "\n" + body);
  return read_fixes(in, "fixes.csv");
}

// ---- reading fixes.csv ----

TEST(ReadFixes, ReadsEveryColumnOfAGoodRow) {
  const auto t = parse_fixes("1.5,7,101.25,-3.5,0.01,0.002,0.04,fixed_lights,6,ok\n");
  ASSERT_TRUE(t.errors.empty()) << t.errors.front();
  ASSERT_EQ(t.rows.size(), 1u);
  const FixRow& f = t.rows[0];
  EXPECT_EQ(f.line, 2u);
  EXPECT_EQ(f.time_s, 1.5);
  EXPECT_EQ(f.station, 7u);
  EXPECT_EQ(f.east_m, 101.25);
  EXPECT_EQ(f.north_m, -3.5);
  EXPECT_EQ(f.cov_ee, 0.01);
  EXPECT_EQ(f.cov_en, 0.002);
  EXPECT_EQ(f.cov_nn, 0.04);
  EXPECT_EQ(f.lights_used, 6u);
  EXPECT_EQ(f.method, "fixed_lights");
  EXPECT_EQ(f.status, "ok");
}

TEST(ReadFixes, AcceptsAFileWithoutTheCovarianceAndLightsUsedColumns) {
  const auto t = parse_fixes("1.5,7,101.25,-3.5,fixed_lights,ok\n", "time_s,station_id,east_m,north_m,method,status");
  ASSERT_TRUE(t.errors.empty()) << t.errors.front();
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_FALSE(t.rows[0].cov_ee || t.rows[0].cov_en || t.rows[0].cov_nn || t.rows[0].lights_used);
}

TEST(ReadFixes, NamesFileLineAndFieldOfEachMalformedRowAndKeepsTheGoodOnes) {
  struct Case {
    const char* row;
    const char* where;
  };
  const Case cases[] = {
      {"1,7,nan,-3.5,,,,fixed_lights,6,ok", "3: field 'east_m'"},              // a fix always has a position
      {"1,7,100,inf,,,,fixed_lights,6,ok", "3: field 'north_m'"},
      {"nan,7,100,-3.5,,,,fixed_lights,6,ok", "3: field 'time_s'"},
      {"1,7,100", "3: field 'north_m'"},                                       // a missing column
      {"1,7,100,-3.5,,,,fixed_lights,6", "3: field 'status'"},                 // the last one missing
      {"1,-7,100,-3.5,,,,fixed_lights,6,ok", "3: field 'station_id'"},
      {"1,7,100,-3.5,-0.01,0,0.04,fixed_lights,6,ok", "3: field 'cov_ee'"},   // negative variance
      {"1,7,100,-3.5,0.01,0,-0.04,fixed_lights,6,ok", "3: field 'cov_nn'"},
      {"1,7,100,-3.5,0.01,0.1,0.04,fixed_lights,6,ok", "3: field 'cov_en'"},  // cov_en^2 > cov_ee cov_nn
      {"1,7,100,-3.5,0.01,,0.04,fixed_lights,6,ok", "3: field 'cov_en'"},     // one of three missing
      {"1,7,100,-3.5,,,,fixed_lights,-1,ok", "3: field 'lights_used'"},
      {"1,7,100,-3.5,,,,,6,ok", "3: field 'method'"},
      {"0.5,7,100,-3.5,,,,fixed_lights,6,ok", "3: field 'time_s'"},           // duplicate of line 2
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.row);
    const auto t = parse_fixes(std::string("0.5,7,95,-3.5,,,,fixed_lights,6,ok\n") + c.row + "\n2,7,110,-3.5,,,,fixed_lights,6,ok\n");
    ASSERT_EQ(t.errors.size(), 1u);
    EXPECT_NE(t.errors[0].find("fixes.csv:" + std::string(c.where)), std::string::npos) << t.errors[0];
    ASSERT_EQ(t.rows.size(), 2u);  // the good rows around it
    EXPECT_EQ(t.rows[0].line, 2u);
    EXPECT_EQ(t.rows[1].line, 4u);
  }
}

TEST(ReadFixes, TreatsAnEmptyOrNanCovarianceAsNoneLikePosesCsv) {
  const auto t = parse_fixes("1,7,100,-3.5,nan,nan,nan,fixed_lights,6,ok\n2,7,110,-3.5,,,,fixed_lights,,ok\n");
  ASSERT_TRUE(t.errors.empty()) << t.errors.front();
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.rows[0].cov_ee || t.rows[1].cov_ee || t.rows[1].lights_used);
}

TEST(ReadFixes, ThrowsInputErrorForAMissingRequiredColumnOrFile) {
  EXPECT_THROW(parse_fixes("1,7,-3.5,fixed_lights,ok\n", "time_s,station_id,north_m,method,status"), InputError);
  EXPECT_THROW(read_fixes_file("no-such-dir/fixes.csv"), InputError);
}

// ---- evaluation ----

TEST(FixedLightsEval, ErrorOfEachFixIsItsDistanceToTheTrueCentreAtItsTime) {
  const RunResult r = evaluate_run(fixes_run(), options());
  const auto plan = planned_fixes();
  std::size_t checked = 0;
  for (const PlannedFix& f : plan) {
    if (!f.matched) continue;
    const auto it = std::find_if(r.matched.begin(), r.matched.end(), [&](const MatchedPose& mp) {
      return mp.ego == f.station && std::abs(mp.time_s - f.t) < kTimeMatch;
    });
    ASSERT_NE(it, r.matched.end()) << "t=" << f.t;
    EXPECT_TRUE(it->absolute);
    EXPECT_EQ(it->neighbour, 0u);
    EXPECT_EQ(it->method, "fixed_lights");
    EXPECT_NEAR(it->error_m, f.error, kRounding) << "t=" << f.t;
    EXPECT_NEAR((it->truth - centre(f.station, f.t)).norm(), 0.0, kRounding);
    ++checked;
  }
  EXPECT_EQ(checked, 8u);
  EXPECT_EQ(r.matched.size(), 8u);
}

TEST(FixedLightsEval, StatisticsOverAllFixesMatchTheHandComputedValues) {
  const RunResult r = evaluate_run(fixes_run(), options());
  ASSERT_EQ(r.methods.size(), 1u);
  const MethodResult& m = method(r, "fixed_lights");
  EXPECT_TRUE(m.absolute);
  EXPECT_EQ(m.rows, 10u);
  EXPECT_EQ(m.unmatched, 2u);
  EXPECT_EQ(m.without_position, 0u);
  // errors 0.01, 0.02, 0.03, 0.04, 0.05, 1, 2, 3: median (0.04 + 0.05) / 2 = 0.045;
  // p95: h = 7 * 0.95 = 6.65 -> 2 + 0.65 * (3 - 2) = 2.65; RMSE sqrt(14.0055 / 8).
  EXPECT_EQ(m.all.errors.count, 8u);
  EXPECT_NEAR(*m.all.errors.median_m, 0.045, kRounding);
  EXPECT_NEAR(*m.all.errors.p95_m, 2.65, kRounding);
  EXPECT_NEAR(*m.all.errors.rmse_m, std::sqrt(14.0055 / 8.0), kRounding);
  EXPECT_NEAR(*m.all.errors.mean_m, 6.15 / 8.0, kRounding);
  EXPECT_NEAR(*m.all.errors.max_m, 3.0, kRounding);
  EXPECT_EQ(m.all.outputs, 10u);
  EXPECT_NEAR(*m.all.ambiguous_share, 0.0, kRatioRounding);
  EXPECT_FALSE(m.all.crlb_m || m.all.candidate_correct_share);
}

TEST(FixedLightsEval, ActiveZoneIsTheLightMapsBoundingBoxAppliedToTheTruePosition) {
  const RunResult r = evaluate_run(fixes_run(), options());
  ASSERT_TRUE(r.lights_zone);
  EXPECT_EQ(r.lights_zone->min_east_m, 94.5);
  EXPECT_EQ(r.lights_zone->max_east_m, 150.0);
  EXPECT_EQ(r.lights_zone->min_north_m, -7.5);
  EXPECT_EQ(r.lights_zone->max_north_m, 0.5);
  for (const PlannedFix& f : planned_fixes()) {
    if (!f.matched) continue;
    for (const MatchedPose& mp : r.matched)
      if (mp.ego == f.station && std::abs(mp.time_s - f.t) < kTimeMatch) {
        EXPECT_EQ(mp.in_active_zone, f.in_zone) << "t=" << f.t;
      }
  }
  // The estimate cannot move a fix into the zone: the 3 m error at t = 0.25 s puts no fix
  // inside that is outside by the truth. The five fixes inside: 0.01 .. 0.05 m.
  const MethodResult& m = method(r, "fixed_lights");
  EXPECT_EQ(m.active_zone.errors.count, 5u);
  EXPECT_NEAR(*m.active_zone.errors.median_m, 0.03, kRounding);
  EXPECT_NEAR(*m.active_zone.errors.p95_m, 0.048, kRounding);  // h = 3.8 -> 0.04 + 0.8 * 0.01
  EXPECT_NEAR(*m.active_zone.errors.rmse_m, std::sqrt(0.0055 / 5.0), kRounding);
  // Edges belong to the zone.
  EXPECT_TRUE(r.lights_zone->contains({94.5, 0.5}));
  EXPECT_TRUE(r.lights_zone->contains({150.0, -7.5}));
  EXPECT_FALSE(r.lights_zone->contains({94.499, -3.5}));
  EXPECT_FALSE(r.lights_zone->contains({100.0, 0.501}));
}

TEST(FixedLightsEval, CoverageCountsTruthInstantsWithAFixOfThatStationNearby) {
  const RunResult r = evaluate_run(fixes_run(), options());
  ASSERT_TRUE(r.truth_instants && r.lights_zone_truth_instants);
  EXPECT_EQ(*r.truth_instants, 42u);
  EXPECT_EQ(*r.lights_zone_truth_instants, 16u);  // station 7 at 0.5 .. 2.0 s
  const MethodResult& m = method(r, "fixed_lights");
  // Station 7's fixes at 0.25, 0.35, 0.55, 0.65, 0.75, 0.85, 1.55 s cover the truth instants
  // 0.2 .. 0.9 s (8) and 1.5, 1.6 s; station 8's at 1.0 s covers 1.0 s: 11 of 42. The fix
  // after the truth's end covers nothing, station 9 has no truth instant.
  EXPECT_EQ(m.all.truth_instants, 42u);
  EXPECT_EQ(m.all.covered_truth_instants, 11u);
  EXPECT_NEAR(*m.all.coverage, 11.0 / 42.0, kRatioRounding);
  // In the zone: 0.5 .. 0.9 s and 1.5, 1.6 s; the zone's instants 1.0 .. 1.4 s and 1.7 .. 2.0 s
  // have no fix: 7 of 16.
  EXPECT_EQ(m.active_zone.truth_instants, 16u);
  EXPECT_EQ(m.active_zone.covered_truth_instants, 7u);
  EXPECT_NEAR(*m.active_zone.coverage, 7.0 / 16.0, kRatioRounding);
  // Coverage of fixes is over truth instants, not links.
  EXPECT_FALSE(m.all.link_instants || m.active_zone.link_instants);
}

TEST(FixedLightsEval, CountsFixesWithoutTruthAsUnmatchedNotEvaluated) {
  const RunResult r = evaluate_run(fixes_run(), options());
  EXPECT_EQ(r.unmatched_outside_span, 1u);     // station 7 at 2.5 s
  EXPECT_EQ(r.unmatched_unknown_station, 1u);  // station 9
  EXPECT_EQ(r.unmatched(), 2u);
  EXPECT_EQ(r.fix_rows, 10u);
}

TEST(FixedLightsEval, NeesMeanUsesOnlyThePositiveDefiniteCovariances) {
  const RunResult r = evaluate_run(fixes_run(), options());
  const MethodResult& m = method(r, "fixed_lights");
  // NEES 1 (t = 0.55 s) and 4 (t = 0.65 s); the singular covariance at 0.75 s gives none.
  ASSERT_TRUE(m.all.nees_mean && m.active_zone.nees_mean);
  EXPECT_NEAR(*m.all.nees_mean, 2.5, kNeesRounding);
  EXPECT_NEAR(*m.active_zone.nees_mean, 2.5, kNeesRounding);
}

TEST(FixedLightsEval, HasNoNearSliceRangeBinsOrTopViewEgo) {
  const RunResult r = evaluate_run(fixes_run(), options());
  const MethodResult& m = method(r, "fixed_lights");
  EXPECT_TRUE(m.by_range.empty());
  EXPECT_EQ(m.near.errors.count, 0u);
  EXPECT_EQ(m.near.outputs, 0u);
  EXPECT_FALSE(r.top_view_ego);  // a fix is no pose in an ego frame
}

TEST(FixedLightsEval, WithoutALightMapHasNoZoneAndNullZoneCoverage) {
  const RunResult r = evaluate_run(fixes_run(false), options());
  EXPECT_FALSE(r.lights_zone || r.lights_zone_truth_instants);
  const MethodResult& m = method(r, "fixed_lights");
  EXPECT_EQ(m.all.errors.count, 8u);
  EXPECT_NEAR(*m.all.coverage, 11.0 / 42.0, kRatioRounding);
  EXPECT_EQ(m.active_zone.errors.count, 0u);
  EXPECT_FALSE(m.active_zone.coverage || m.active_zone.truth_instants);
}

// The relative-pose fixture (fixture.hpp) with this file's fixes beside it: stations 7 and 8
// join the truth, the poses stay those of stations 1, 2, 4, 5.
RunInput combined_run(bool with_fixes) {
  RunInput run;
  run.scenario = "known";
  run.fleet = "single";
  std::string truth = test::truth_csv(), mine = truth_csv();
  truth += mine.substr(mine.find('\n') + 1);  // without the second header
  std::istringstream poses(test::poses_csv(test::planned_poses())), t(truth), links(test::links_csv()),
      f(fixes_csv(planned_fixes()));
  run.poses = read_poses(poses, "poses.csv");
  run.truth = read_truth(t, "truth.csv");
  run.links = read_links(links, "links.csv");
  if (with_fixes) {
    run.fixes = read_fixes(f, "fixes.csv");
    run.lights = light_map();
  }
  return run;
}

TEST(FixedLightsEval, LeavesEveryRelativePoseResultAndTheTargetsUnchanged) {
  const RunResult without = evaluate_run(combined_run(false), options());
  const RunResult with = evaluate_run(combined_run(true), options());
  ASSERT_EQ(with.methods.size(), without.methods.size() + 1);
  EXPECT_EQ(with.methods[0].method, "window");  // the report's order: fixed_lights after window
  EXPECT_EQ(with.methods[1].method, "fixed_lights");
  for (const MethodResult& a : without.methods) {
    SCOPED_TRACE(a.method);
    const MethodResult& b = method(with, a.method);
    EXPECT_FALSE(b.absolute);
    EXPECT_EQ(b.all.errors.count, a.all.errors.count);
    EXPECT_EQ(b.all.errors.median_m, a.all.errors.median_m);
    EXPECT_EQ(b.all.coverage, a.all.coverage);
    EXPECT_EQ(b.active_zone.errors.count, a.active_zone.errors.count);
    EXPECT_EQ(b.near.errors.count, a.near.errors.count);
    EXPECT_EQ(b.near.coverage, a.near.coverage);
    EXPECT_EQ(b.by_range.size(), a.by_range.size());
  }
  EXPECT_EQ(with.top_view_ego, without.top_view_ego);
  EXPECT_EQ(method(with, "fixed_lights").all.errors.count, 8u);
  const TargetsCheck ta = check_targets(without, Lighting::night, options()),
                     tb = check_targets(with, Lighting::night, options());
  ASSERT_EQ(ta.targets.size(), tb.targets.size());
  for (std::size_t i = 0; i < ta.targets.size(); ++i) {
    EXPECT_EQ(ta.targets[i].value, tb.targets[i].value) << ta.targets[i].name;
    EXPECT_EQ(ta.targets[i].verdict, tb.targets[i].verdict) << ta.targets[i].name;
  }
}

TEST(FixedLightsEval, RefusesAMethodInBothPosesAndFixesAndALightMapWithoutLights) {
  RunInput both = combined_run(true);
  std::istringstream f(std::string(kFixHeader) + "\n1,7,100,-3.5,,,,window,6,ok\n");
  both.fixes = read_fixes(f, "fixes.csv");
  try {
    evaluate_run(both, options());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fixes.csv:2: method 'window'"), std::string::npos) << e.what();
  }
  RunInput empty = fixes_run();
  empty.lights->lights.clear();
  try {
    evaluate_run(empty, options());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test.lights.json: lights"), std::string::npos) << e.what();
  }
}

// ---- files and report ----

std::string light_map_json() {
  std::ostringstream s;
  s << "{\"lights\":[";
  const auto m = light_map();
  for (std::size_t i = 0; i < m.lights.size(); ++i)
    s << (i ? "," : "") << "{\"light_id\":" << m.lights[i].light_id << ",\"x_m\":" << num(m.lights[i].position.x())
      << ",\"y_m\":" << num(m.lights[i].position.y()) << ",\"z_m\":5,\"power_w\":10,\"half_power_angle_deg\":60}";
  s << "]}\n";
  return s.str();
}

TEST(FixedLightsEval, LoadRunReadsFixesAndTheLightMapAndCarriesRejectedRows) {
  test::ScratchDir dir;
  RunFiles files;
  files.scenario = "tunnel";
  files.fleet = "single";
  files.poses_path = dir.write("poses.csv", test::poses_csv({}));
  files.truth_path = dir.write("truth.csv", truth_csv());
  files.fixes_path = dir.write("fixes.csv", fixes_csv(planned_fixes()) + "1,7,nan,-3.5,,,,fixed_lights,6,ok\n");
  files.lights_path = dir.write("tunnel.lights.json", light_map_json());
  const RunInput in = load_run(files);
  ASSERT_TRUE(in.fixes && in.lights);
  EXPECT_EQ(in.fixes->rows.size(), 10u);
  EXPECT_EQ(in.lights->lights.size(), 5u);
  const RunResult r = evaluate_run(in, options());
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_NE(r.rejected[0].find("fixes.csv:12: field 'east_m'"), std::string::npos) << r.rejected[0];
  EXPECT_EQ(r.lights_source, *files.lights_path);
  EXPECT_EQ(r.light_count, 5u);
  EXPECT_EQ(method(r, "fixed_lights").active_zone.errors.count, 5u);

  files.lights_path = dir.write("bad.lights.json", "{\"lights\":[{\"light_id\":2147483648,\"x_m\":1}]}");
  try {
    load_run(files);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.lights.json: lights[0]"), std::string::npos) << e.what();
  }
}

TEST(FixedLightsReport, JsonHasTheMethodItsZoneCoverageAndDefinitions) {
  const Report report = evaluate({fixes_run()}, options());
  const auto j = nlohmann::ordered_json::parse(report_json(report));
  const auto& run = j.at("scenarios").at("tunnel").at("single");
  const auto& m = run.at("methods").at("fixed_lights");
  EXPECT_EQ(m.at("kind"), "absolute_fix");
  EXPECT_EQ(m.at("count").get<int>(), 8);
  EXPECT_EQ(m.at("outputs").get<int>(), 10);
  EXPECT_EQ(m.at("unmatched").get<int>(), 2);
  EXPECT_NEAR(m.at("median_m").get<double>(), 0.045, kRounding);
  EXPECT_NEAR(m.at("p95_m").get<double>(), 2.65, kRounding);
  EXPECT_NEAR(m.at("coverage").get<double>(), 11.0 / 42.0, kRatioRounding);
  EXPECT_EQ(m.at("truth_instants").get<int>(), 42);
  EXPECT_EQ(m.at("covered_truth_instants").get<int>(), 11);
  EXPECT_NEAR(m.at("nees_mean").get<double>(), 2.5, kNeesRounding);
  EXPECT_TRUE(m.at("link_instants").is_null());
  EXPECT_TRUE(m.at("error_vs_range").empty());
  EXPECT_TRUE(m.at("near").is_null());
  const auto& z = m.at("active_zone");
  EXPECT_EQ(z.at("count").get<int>(), 5);
  EXPECT_NEAR(z.at("median_m").get<double>(), 0.03, kRounding);
  EXPECT_NEAR(z.at("coverage").get<double>(), 7.0 / 16.0, kRatioRounding);
  EXPECT_EQ(z.at("truth_instants").get<int>(), 16);

  const auto& in = run.at("inputs");
  EXPECT_EQ(in.at("fixes"), "fixes.csv");
  EXPECT_EQ(in.at("fix_rows").get<int>(), 10);
  EXPECT_EQ(in.at("lights"), "test.lights.json");
  EXPECT_EQ(in.at("light_count").get<int>(), 5);
  EXPECT_EQ(in.at("lights_zone").at("min_east_m").get<double>(), 94.5);
  EXPECT_EQ(in.at("lights_zone").at("max_north_m").get<double>(), 0.5);
  EXPECT_EQ(in.at("truth_instants").get<int>(), 42);
  EXPECT_EQ(in.at("lights_zone_truth_instants").get<int>(), 16);
  EXPECT_EQ(in.at("unmatched_poses").get<int>(), 2);

  const auto& d = j.at("definitions");
  EXPECT_NE(d.at("active_zone_fixed_lights").get<std::string>().find("seed 001"), std::string::npos);
  EXPECT_NE(d.at("active_zone_fixed_lights").get<std::string>().find("bounding box"), std::string::npos);
  EXPECT_NE(d.at("fixed_lights").get<std::string>().find("true centre"), std::string::npos);
  EXPECT_NE(d.at("coverage_fixed_lights").get<std::string>().find("truth instants"), std::string::npos);
}

TEST(FixedLightsReport, RelativePoseMethodsSayTheyAreRelativeInJson) {
  const Report report = evaluate({combined_run(true)}, options());
  const auto j = nlohmann::ordered_json::parse(report_json(report));
  const auto& methods = j.at("scenarios").at("known").at("single").at("methods");
  EXPECT_EQ(methods.at("window").at("kind"), "relative_pose");
  EXPECT_FALSE(methods.at("window").contains("truth_instants"));
  EXPECT_TRUE(methods.at("window").at("near").is_object());
  EXPECT_EQ(methods.at("fixed_lights").at("kind"), "absolute_fix");
}

TEST(FixedLightsReport, MarkdownShowsFixedLightsInTheMethodTableButNotInTheNearSlice) {
  const Report report = evaluate({combined_run(true)}, options());
  const std::string md = report_markdown(report);
  const RunResult& r = report.runs.front();
  const std::string table = run_table_markdown(r), near = near_table_markdown(r, report.options);
  EXPECT_NE(table.find("| window | "), std::string::npos) << table;
  // coverage 11 of 126 truth instants (the fixture's 84 and this file's 42): 0.087
  EXPECT_NE(table.find("| fixed_lights | 8 | 0.087 | 0.045 | 2.650 |"), std::string::npos) << table;
  EXPECT_EQ(near.find("fixed_lights"), std::string::npos) << near;
  EXPECT_NE(md.find("Method fixed_lights:"), std::string::npos);
  EXPECT_NE(md.find("Fixes: 10 rows (fixes.csv); 5 lights (test.lights.json), zone east 94.5 .. 150.0 m"),
            std::string::npos)
      << md;
}

TEST(FixedLightsPlots, WritesTheFixErrorCdfOfAllFixesAndOfTheActiveZone) {
  test::ScratchDir dir;
  RunResult r = evaluate_run(combined_run(true), options());
  const PlotFiles p = write_plots(r, options(), dir.root().string());
  // The data are written with or without gnuplot: 8 fixes in all, 5 in the zone.
  const auto data_lines = [&](const std::string& name) {
    std::istringstream s(test::slurp(dir.path("plot_data/" + name)));
    std::size_t n = 0;
    for (std::string line; std::getline(s, line);) n += !line.empty() && line[0] != '#';
    return n;
  };
  EXPECT_EQ(data_lines("fix_cdf_0_all.dat"), 8u);
  EXPECT_EQ(data_lines("fix_cdf_0_zone.dat"), 5u);
  const std::string script = test::slurp(dir.path("plot_data/plots.gp"));
  EXPECT_NE(script.find("set output 'fix_error_cdf.png'"), std::string::npos);
  // The relative-pose plots do not show the fixes.
  EXPECT_EQ(script.find("'fixed_lights (n = "), std::string::npos);
  EXPECT_EQ(script.find("fixed_lights estimates"), std::string::npos);
  if (gnuplot_png_terminal().empty()) GTEST_SKIP() << "gnuplot not installed";
  EXPECT_TRUE(p.warnings.empty()) << p.warnings.front();
  ASSERT_EQ(p.pngs.size(), 4u);
  EXPECT_EQ(test::slurp(dir.path("fix_error_cdf.png")).substr(0, 8), "\x89PNG\r\n\x1a\n");
}

TEST(FixedLightsPlots, AddsNoFixPlotToARunWithoutFixes) {
  test::ScratchDir dir;
  const RunResult r = evaluate_run(combined_run(false), options());
  const PlotFiles p = write_plots(r, options(), dir.root().string());
  EXPECT_EQ(test::slurp(dir.path("plot_data/plots.gp")).find("fix_error_cdf"), std::string::npos);
  if (gnuplot_png_terminal().empty()) GTEST_SKIP() << "gnuplot not installed";
  EXPECT_EQ(p.pngs.size(), 3u);
}

}  // namespace
}  // namespace fixed_lights_eval_test
}  // namespace v2vlp::evaluation
