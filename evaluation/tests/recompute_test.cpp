// The report's numbers can be recomputed from poses.csv and truth.csv alone: this test writes
// the files, runs the evaluation from them, and recomputes the median, RMSE and count per
// method with its own small parser and its own interpolation (unwrapped headings in
// degrees rather than yaw differences), then compares with report.json as written.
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

TEST(Recompute, MedianRmseAndCountOfTheReportFollowFromTheCsvFiles) {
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
  std::map<std::string, std::vector<double>> errors;
  const auto pose_rows = split_file(poses);
  for (std::size_t i = 1; i < pose_rows.size(); ++i) {
    const auto& f = pose_rows[i];
    const double t = std::stod(f[0]);
    double ee, en, ey, ne, nn, ny;
    if (!truth_at(tracks[std::stoul(f[1])], t, ee, en, ey) || !truth_at(tracks[std::stoul(f[2])], t, ne, nn, ny)) continue;
    const double de = ne - ee, dn = nn - en;
    const double fwd = std::cos(ey) * de + std::sin(ey) * dn, left = -std::sin(ey) * de + std::cos(ey) * dn;
    errors[f[7]].push_back(std::hypot(std::stod(f[3]) - fwd, std::stod(f[4]) - left));
  }
  ASSERT_EQ(errors.size(), 3u);
  for (auto& [m, e] : errors) {
    SCOPED_TRACE(m);
    std::sort(e.begin(), e.end());
    const std::size_t n = e.size();
    const double median = n % 2 ? e[n / 2] : 0.5 * (e[n / 2 - 1] + e[n / 2]);
    double sq = 0.0;
    for (double v : e) sq += v * v;
    const auto& mj = methods_json.at(m);
    EXPECT_EQ(mj.at("count").get<std::size_t>(), n);
    EXPECT_NEAR(mj.at("median_m").get<double>(), median, kRecomputeTolerance);
    EXPECT_NEAR(mj.at("rmse_m").get<double>(), std::sqrt(sq / static_cast<double>(n)), kRecomputeTolerance);
  }
}

}  // namespace
}  // namespace v2vlp::evaluation
