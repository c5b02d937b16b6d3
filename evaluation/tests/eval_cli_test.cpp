// `v2vlp eval` run as a user runs it: exit status, messages naming file, line and field,
// the printed table and plot paths, and the files in --out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fixture.hpp"
#include "v2vlp/evaluation/plots.hpp"
#include "cli_support.hpp"

namespace v2vlp::evaluation {
namespace {

using cli_test::run_cli;

struct Files {
  test::ScratchDir dir;
  std::string poses, truth, links;
  explicit Files(const std::string& extra_pose_rows = "") {
    poses = dir.write("poses.csv", test::poses_csv(test::planned_poses()) + extra_pose_rows);
    truth = dir.write("truth.csv", test::truth_csv());
    links = dir.write("links.csv", test::links_csv());
  }
};

TEST(EvalCli, PrintsTheTableAndPlotPathsAndWritesTheReport) {
  Files f;
  const std::string out = f.dir.path("out");
  const auto r = run_cli({"eval", "--poses", f.poses, "--truth", f.truth, "--links", f.links, "--scenario", "known",
                          "--fleet-name", "single", "--out", out, "--coverage-window", "0.08"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("## known / single"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| window | 13 | 0.550 | 0.070 | 0.580 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| gnss_diff | 4 | 0.200 | 2.500 | 3.850 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report: " + out + "/report.json"), std::string::npos) << r.out;
  // Unmatched poses are reported, not dropped silently.
  EXPECT_NE(r.err.find("2 pose(s) without truth"), std::string::npos) << r.err;
  std::ifstream in(out + "/report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["scenarios"]["known"]["single"]["methods"]["window"]["coverage"].get<double>(), 0.55, 1e-12);
  if (gnuplot_png_terminal().empty()) GTEST_SKIP() << "gnuplot not installed";
  for (const char* png : {"error_cdf.png", "error_vs_range.png", "top_view.png"}) {
    EXPECT_NE(r.out.find("plot:   " + out + "/" + png), std::string::npos) << png;
    EXPECT_TRUE(std::filesystem::exists(out + "/" + png)) << png;
  }
}

TEST(EvalCli, RejectsMalformedRowsByFileLineAndFieldAndEvaluatesTheRest) {
  Files f("0.5,1,2,abc,1,0,1,window,ok\n0.6,1,2,1,1,0,1,window,\n");
  const auto r = run_cli({"eval", "--poses", f.poses, "--truth", f.truth, "--out", f.dir.path("out"), "--no-plots"});
  EXPECT_EQ(r.exit_status, 1) << r.err;
  // The fixture writes a header and 20 planned rows: the bad ones are lines 22 and 23.
  EXPECT_NE(r.err.find(f.poses + ":22: field 'x_forward_m'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(f.poses + ":23: field 'status'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 row(s) rejected"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("| window | 13 |"), std::string::npos) << r.out;
}

TEST(EvalCli, ExitsWithTwoWhenAnInputCannotBeRead) {
  Files f;
  const auto missing = run_cli({"eval", "--poses", f.dir.path("nope.csv"), "--truth", f.truth, "--out", f.dir.path("o")});
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("nope.csv: cannot open"), std::string::npos) << missing.err;
  const std::string bad = f.dir.write("bad_truth.csv", "time_s,station_id,east_m,north_m\n0,1,0,0\n");
  const auto header = run_cli({"eval", "--poses", f.poses, "--truth", bad, "--out", f.dir.path("o")});
  EXPECT_EQ(header.exit_status, 2);
  EXPECT_NE(header.err.find("bad_truth.csv:1: field 'heading_deg'"), std::string::npos) << header.err;
  EXPECT_EQ(run_cli({"eval", "--truth", f.truth}).exit_status, 2);
  EXPECT_EQ(run_cli({"eval", "--poses", f.poses, "--truth", f.truth, "--range-bin", "0"}).exit_status, 2);
}

TEST(EvalCli, AddsTheGnssDiffBaselineFromGnssCsvAndNeedsLinksForIt) {
  test::ScratchDir dir;
  const std::string poses = dir.write("poses.csv", test::poses_csv({}));
  const std::string truth = dir.write("truth.csv", test::truth_csv());
  const std::string links = dir.write("links.csv", test::gnss_links_csv());
  const std::string gnss = dir.write("gnss.csv", test::gnss_csv() + "0.1,2,1,\n");
  const std::string out = dir.path("out");
  const auto r = run_cli({"eval", "--poses", poses, "--truth", truth, "--links", links, "--gnss", gnss, "--scenario",
                          "known", "--fleet-name", "single", "--out", out, "--no-plots"});
  // The malformed GNSS row is named and rejected (exit 1); the other fixes are evaluated.
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find(gnss + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("field 'north_m'"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("| gnss_diff | 10 |"), std::string::npos) << r.out;  // gnss_diff_test.cpp has the by-hand values
  std::ifstream in(out + "/report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scenarios"]["known"]["single"]["inputs"]["gnss"].get<std::string>(), gnss);

  const auto no_links = run_cli({"eval", "--poses", poses, "--truth", truth, "--gnss", gnss, "--out", out});
  EXPECT_EQ(no_links.exit_status, 2);
  EXPECT_NE(no_links.err.find("--gnss needs --links"), std::string::npos) << no_links.err;
  const auto missing = run_cli({"eval", "--poses", poses, "--truth", truth, "--links", links, "--gnss",
                                dir.path("absent.csv"), "--out", out});
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("absent.csv: cannot open"), std::string::npos) << missing.err;
}

TEST(EvalCli, AddsTheFixedLightsMethodFromFixesCsvAndItsZoneFromTheLightMap) {
  Files f;
  // Station 2 at (2, 12.5) m at 0.5 s, fixed 0.5 m off (0.3, 0.4); station 1 at the origin at
  // 1 s, 0.1 m off; the third row is malformed. The lights' box (-1 .. 3, 0 .. 20 m) holds both.
  const std::string fixes = f.dir.write("fixes.csv",
                                        "time_s,station_id,east_m,north_m,cov_ee,cov_en,cov_nn,method,lights_used,status\n"
                                        "0.5,2,2.3,12.9,0.01,0,0.01,fixed_lights,4,ok\n"
                                        "1,1,0,-0.1,0.01,0,0.01,fixed_lights,4,ok\n"
                                        "1.5,2,nan,17.5,0.01,0,0.01,fixed_lights,4,ok\n");
  const std::string lights = f.dir.write(
      "box.lights.json",
      "{\"lights\":[{\"light_id\":2147483648,\"x_m\":-1,\"y_m\":0,\"z_m\":5,\"power_w\":10,\"half_power_angle_deg\":60},"
      "{\"light_id\":2147483649,\"x_m\":3,\"y_m\":20,\"z_m\":5,\"power_w\":10,\"half_power_angle_deg\":60}]}");
  const std::string out = f.dir.path("out");
  const auto r = run_cli({"eval", "--poses", f.poses, "--truth", f.truth, "--fixes", fixes, "--lights", lights,
                          "--scenario", "known", "--fleet-name", "single", "--out", out, "--no-plots"});
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find(fixes + ":4: field 'east_m'"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("| window | 13 |"), std::string::npos) << r.out;             // unchanged beside it
  EXPECT_NE(r.out.find("| fixed_lights | 2 | "), std::string::npos) << r.out;
  std::ifstream in(out + "/report.json");
  const auto j = nlohmann::json::parse(in);
  const auto& m = j["scenarios"]["known"]["single"]["methods"]["fixed_lights"];
  EXPECT_NEAR(m["median_m"].get<double>(), 0.3, 1e-12);  // errors 0.1 and 0.5, each off by ulps of 12.9 m (2e-15 m)
  EXPECT_EQ(m["active_zone"]["count"].get<int>(), 2);
  EXPECT_EQ(j["scenarios"]["known"]["single"]["inputs"]["lights"].get<std::string>(), lights);

  const auto bad_map = run_cli({"eval", "--poses", f.poses, "--truth", f.truth, "--fixes", fixes, "--lights",
                                f.dir.path("absent.lights.json"), "--out", out, "--no-plots"});
  EXPECT_EQ(bad_map.exit_status, 2);
  EXPECT_NE(bad_map.err.find("absent.lights.json: cannot open"), std::string::npos) << bad_map.err;
}

TEST(EvalCli, HelpDescribesTheInputsAndExitStatus) {
  const auto r = run_cli({"eval", "--help"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_NE(r.out.find("time_s,station_id,east_m,north_m,heading_deg"), std::string::npos);
  EXPECT_NE(r.out.find("--fixes"), std::string::npos);
  EXPECT_NE(r.out.find("--lights"), std::string::npos);
  EXPECT_NE(r.out.find("Exit status"), std::string::npos);
}

}  // namespace
}  // namespace v2vlp::evaluation
