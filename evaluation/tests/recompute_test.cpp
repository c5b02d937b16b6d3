// The report's numbers can be recomputed from poses.csv and truth.csv alone (gnss_diff: from
// gnss.csv, truth.csv and links.csv): this test writes
// the files, runs the evaluation from them, and recomputes the median, RMSE and count per
// method, over all poses and over the near slice (true range <= 10 m), with its own small
// parser and its own interpolation (unwrapped headings in degrees rather than yaw
// differences), then compares with report.json as written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "fixture.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/report.hpp"

namespace v2vlp::evaluation {
namespace recompute_test {  // the file's own names: test files share unity batches
namespace {

// Two independent computations of the same error differ only in rounding of ~20 m coordinates.
constexpr double kRecomputeTolerance = 1e-9;

std::vector<std::vector<std::string>> split_file(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string field; std::getline(s, field, ',');) f.push_back(field);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

struct Sample {
  double t, e, n, h;
};

// Own interpolation, in the file's units: degrees clockwise from north, unwrapped per bracket.
bool truth_at(const std::vector<Sample>& s, double t, double& e, double& n, double& yaw) {
  if (s.empty() || t < s.front().t || t > s.back().t) return false;
  std::size_t i = 0;
  while (i + 1 < s.size() && s[i + 1].t < t) ++i;
  const Sample& a = s[i];
  const Sample& b = i + 1 < s.size() ? s[i + 1] : s[i];
  const double w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  e = a.e + w * (b.e - a.e);
  n = a.n + w * (b.n - a.n);
  // Unwrap the later heading next to the earlier one, interpolate in degrees, then convert.
  double hb = b.h;
  while (hb - a.h > 180.0) hb -= 360.0;
  while (hb - a.h < -180.0) hb += 360.0;
  yaw = (90.0 - (a.h + w * (hb - a.h))) * kPi / 180.0;
  return true;
}

// Issue 6's slice, as report.json's definitions state it: the true range, any direction.
constexpr double kNearRangeM = 10.0;

struct Figures {
  std::size_t count;
  double median, rmse;
};
Figures figures(std::vector<double> e) {
  std::sort(e.begin(), e.end());
  const std::size_t n = e.size();
  const double median = n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
  double sq = 0.0;
  for (double v : e) sq += v * v;
  return {n, median, std::sqrt(sq / static_cast<double>(n))};
}

void expect_figures(const nlohmann::json& j, const std::vector<double>& errors) {
  const Figures f = figures(errors);
  EXPECT_EQ(j.at("count").get<std::size_t>(), f.count);
  EXPECT_NEAR(j.at("median_m").get<double>(), f.median, kRecomputeTolerance);
  EXPECT_NEAR(j.at("rmse_m").get<double>(), f.rmse, kRecomputeTolerance);
}

TEST(Recompute, MedianRmseAndCountOfTheReportAndItsNearSliceFollowFromTheCsvFiles) {
  test::ScratchDir dir;
  // Random poses at random times (between truth samples) with random offsets.
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> time(0.0, 2.0);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<test::PlannedPose> plan;
  const char* methods[] = {"window", "snapshot", "gnss_diff"};
  for (int i = 0; i < 600; ++i) {
    const double dx = noise(rng) * (1 + i % 3), dy = noise(rng) * (1 + i % 3);
    const std::uint32_t nb = i % 7 == 0 ? 4u : 2u;
    plan.push_back({time(rng), 1, nb, std::hypot(dx, dy), std::atan2(dy, dx), methods[i % 3], "ok"});
  }
  const std::string poses = dir.write("poses.csv", test::poses_csv(plan));
  const std::string truth = dir.write("truth.csv", test::truth_csv());

  RunFiles files;
  files.scenario = "recompute";
  files.fleet = "single";
  files.poses_path = poses;
  files.truth_path = truth;
  const auto written = write_report(evaluate({load_run(files)}, Options{}), dir.path("out"), false);
  std::ifstream report_in(written.report_json);
  const auto report = nlohmann::json::parse(report_in);
  const auto& methods_json = report.at("scenarios").at("recompute").at("single").at("methods");

  // Independent recomputation.
  std::map<std::uint32_t, std::vector<Sample>> tracks;
  const auto truth_rows = split_file(truth);
  for (std::size_t i = 1; i < truth_rows.size(); ++i) {
    const auto& f = truth_rows[i];
    tracks[static_cast<std::uint32_t>(std::stoul(f[1]))].push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4])});
  }
  for (auto& [id, s] : tracks) std::sort(s.begin(), s.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
  std::map<std::string, std::vector<double>> errors, near_errors;
  const auto pose_rows = split_file(poses);
  for (std::size_t i = 1; i < pose_rows.size(); ++i) {
    const auto& f = pose_rows[i];
    const double t = std::stod(f[0]);
    double ee, en, ey, ne, nn, ny;
    if (!truth_at(tracks[std::stoul(f[1])], t, ee, en, ey) || !truth_at(tracks[std::stoul(f[2])], t, ne, nn, ny)) continue;
    const double de = ne - ee, dn = nn - en;
    const double fwd = std::cos(ey) * de + std::sin(ey) * dn, left = -std::sin(ey) * de + std::cos(ey) * dn;
    const double error = std::hypot(std::stod(f[3]) - fwd, std::stod(f[4]) - left);
    errors[f[7]].push_back(error);
    if (std::hypot(fwd, left) <= kNearRangeM) near_errors[f[7]].push_back(error);
  }
  ASSERT_EQ(errors.size(), 3u);
  ASSERT_EQ(near_errors.size(), 3u);  // station 4 (9.4 m away) is near, station 2 (>= 10.2 m) is not
  for (const auto& [m, e] : errors) {
    SCOPED_TRACE(m);
    expect_figures(methods_json.at(m), e);
    ASSERT_GT(near_errors[m].size(), 10u);
    ASSERT_LT(near_errors[m].size(), e.size());
    expect_figures(methods_json.at(m).at("near"), near_errors[m]);
  }
}

TEST(Recompute, GnssDiffFiguresOfTheReportAndItsNearSliceFollowFromTheGnssTruthAndLinksFiles) {
  test::ScratchDir dir;
  // GNSS fixes every 0.05 s: the analytic centres plus random-walk errors (metres, as GNSS);
  // links of pairs (1, 2) and (1, 4) at random 10 ms instants.
  std::mt19937 rng(20240612);
  std::normal_distribution<double> step(0.0, 0.3);
  std::bernoulli_distribution visible(0.7);
  std::ostringstream gnss;
  gnss << "time_s,station_id,east_m,north_m\n";
  std::map<std::uint32_t, Eigen::Vector2d> walk{{1u, Eigen::Vector2d::Zero()}, {2u, Eigen::Vector2d::Zero()}, {4u, Eigen::Vector2d::Zero()}};
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    for (std::uint32_t station : {1u, 2u, 4u}) {
      walk.at(station) += Eigen::Vector2d(step(rng), step(rng));
      const Eigen::Vector2d c = (station == 1 ? Eigen::Vector2d::Zero() : test::neighbour_centre(station, t)) + walk[station];
      gnss << test::num(t) << "," << station << "," << test::num(c.x()) << "," << test::num(c.y()) << "\n";
    }
  }
  std::ostringstream links;
  links << "time_s,ego_station_id,neighbour_station_id\n";
  for (int k = 0; k < 200; ++k)
    for (std::uint32_t nb : {2u, 4u})
      if (visible(rng)) links << test::num(0.01 * k) << ",1," << nb << "\n";
  const std::string poses = dir.write("poses.csv", test::poses_csv({}));
  const std::string truth = dir.write("truth.csv", test::truth_csv());
  const std::string links_path = dir.write("links.csv", links.str());
  const std::string gnss_path = dir.write("gnss.csv", gnss.str());

  RunFiles files;
  files.scenario = "recompute";
  files.fleet = "single";
  files.poses_path = poses;
  files.truth_path = truth;
  files.links_path = links_path;
  files.gnss_path = gnss_path;
  const Options options;
  const auto written = write_report(evaluate({load_run(files)}, options), dir.path("out"), false);
  std::ifstream report_in(written.report_json);
  const auto report = nlohmann::json::parse(report_in);
  const auto& run = report.at("scenarios").at("recompute").at("single");
  const auto& g = run.at("methods").at("gnss_diff");

  // Independent recomputation, following the documented definition.
  std::map<std::uint32_t, std::vector<Sample>> tracks, fixes;
  const auto truth_rows = split_file(truth);
  for (std::size_t i = 1; i < truth_rows.size(); ++i) {
    const auto& f = truth_rows[i];
    tracks[static_cast<std::uint32_t>(std::stoul(f[1]))].push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4])});
  }
  const auto gnss_rows = split_file(gnss_path);
  for (std::size_t i = 1; i < gnss_rows.size(); ++i) {
    const auto& f = gnss_rows[i];
    fixes[static_cast<std::uint32_t>(std::stoul(f[1]))].push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), 0.0});
  }
  std::map<std::uint32_t, std::vector<double>> instants;  // neighbour -> link times (ego is 1)
  const auto link_rows = split_file(links_path);
  for (std::size_t i = 1; i < link_rows.size(); ++i) instants[static_cast<std::uint32_t>(std::stoul(link_rows[i][2]))].push_back(std::stod(link_rows[i][0]));
  std::vector<double> errors, near_errors;
  std::size_t near_instants = 0, near_covered = 0;
  for (auto& [nb, times] : instants) {
    std::sort(times.begin(), times.end());
    double last = -1e9;
    std::vector<double> outputs;
    for (const double t : times) {
      if (t - last < options.gnss_diff_period_s - 1e-9) continue;  // at most one per 0.1 s
      last = t;
      outputs.push_back(t);
      double ee, en, ey, ne, nn, ny, fe, fn, fy, ge, gn, gy;
      ASSERT_TRUE(truth_at(tracks[1], t, ee, en, ey) && truth_at(tracks[nb], t, ne, nn, ny));
      ASSERT_TRUE(truth_at(fixes[1], t, fe, fn, fy) && truth_at(fixes[nb], t, ge, gn, gy));
      // The fixes' difference turned by the ego's TRUE heading, against the true relative position.
      const double de = ge - fe, dn = gn - fn, te = ne - ee, tn = nn - en;
      const double fwd = std::cos(ey) * de + std::sin(ey) * dn, left = -std::sin(ey) * de + std::cos(ey) * dn;
      const double tfwd = std::cos(ey) * te + std::sin(ey) * tn, tleft = -std::sin(ey) * te + std::cos(ey) * tn;
      errors.push_back(std::hypot(fwd - tfwd, left - tleft));
      if (std::hypot(tfwd, tleft) <= kNearRangeM) near_errors.push_back(errors.back());
    }
    // Near coverage: a near link instant with an output within +-coverage_window_s.
    for (const double t : times) {
      double ee, en, ey, ne, nn, ny;
      ASSERT_TRUE(truth_at(tracks[1], t, ee, en, ey) && truth_at(tracks[nb], t, ne, nn, ny));
      if (std::hypot(ne - ee, nn - en) > kNearRangeM) continue;  // the range is the same in any frame
      ++near_instants;
      if (std::any_of(outputs.begin(), outputs.end(),
                      [&](double o) { return std::abs(o - t) <= options.coverage_window_s; }))
        ++near_covered;
    }
  }
  ASSERT_GT(errors.size(), 30u);
  expect_figures(g, errors);
  ASSERT_GT(near_errors.size(), 10u);
  ASSERT_LT(near_errors.size(), errors.size());
  expect_figures(g.at("near"), near_errors);
  EXPECT_EQ(run.at("inputs").at("near_link_instants").get<std::size_t>(), near_instants);
  EXPECT_EQ(g.at("near").at("covered_link_instants").get<std::size_t>(), near_covered);
  EXPECT_NEAR(g.at("near").at("coverage").get<double>(),
              static_cast<double>(near_covered) / static_cast<double>(near_instants), kRecomputeTolerance);
}

}  // namespace
}  // namespace recompute_test
}  // namespace v2vlp::evaluation
