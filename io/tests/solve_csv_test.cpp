// The `v2vlp solve` row parser: rows written from the forward model solve back to the truth, and
// every rejected field is named.
#include "v2vlp/io/solve_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::io {
namespace solve_csv_test {  // the file's own names: test files share unity batches
namespace {

constexpr const char* kHeader =
    "id,tx_power_w,lambertian_order,rx_area_m2,rx_gain,noise_w,rx_fov_deg,"
    "tx_heading1_deg,rx_heading1_deg,rss1_w,tx_heading2_deg,rx_heading2_deg,rss2_w,range_change_m\n";

// Parses the single data row of `csv` (kHeader's columns unless the text has its own header).
SolveRow parse_one(const std::string& csv) {
  std::istringstream in(csv);
  CsvReader reader(in, "rows.csv");
  const SolveColumns columns = solve_columns(reader);
  CsvRow row;
  EXPECT_TRUE(reader.next(row));
  return parse_solve_row(reader, columns, row);
}

// The field named by the CsvError that parsing `csv` throws ("" when it does not throw).
std::string rejected_field(const std::string& csv) {
  try {
    parse_one(csv);
  } catch (const CsvError& e) {
    EXPECT_EQ(e.source(), "rows.csv");
    EXPECT_EQ(e.line(), 2u);
    return e.field();
  }
  return "";
}

TEST(SolveCsvRow, RowsWrittenFromTheForwardModelSolveBackToTheTrueRelativePosition) {
  // The row goes through decimal text (format_double round-trips exactly) and the heading
  // conversion (~1e-15 rad); the rx-rotation closed form amplifies that by 1/sin(delta) <= 12
  // at the smallest 5 deg turn and by the range (<= 30 m): 1e-7 m is still a thousand times that.
  constexpr double kPositionTolerance = 1e-7;
  constexpr int kDraws = 2000;
  std::mt19937_64 rng(20240501);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Emitter led{1.5, 1.7};
  Detector pd;
  pd.area_m2 = 4e-5;
  pd.gain = 2.0;
  pd.noise_w = 1e-9;
  pd.fov_rad = deg_to_rad(70.0);
  const Channel truth_channel(led, pd);
  int solved = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double bearing = kPi * (2.0 * unit(rng) - 1.0);
    const double range = 1.0 + 29.0 * unit(rng);
    const double theta1 = deg_to_rad(-65.0 + 130.0 * unit(rng));
    const double delta = deg_to_rad(5.0 + 25.0 * unit(rng)) * (unit(rng) < 0.5 ? -1.0 : 1.0);
    const double phi = deg_to_rad(-80.0 + 160.0 * unit(rng));
    const double pd_yaw1 = wrap_pi(bearing - theta1), pd_yaw2 = wrap_pi(pd_yaw1 + delta);
    const double led_yaw = wrap_pi(bearing + kPi - phi);
    const Eigen::Vector2d led_pos = range * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    const auto p1 = truth_channel.received_power(led_pos, led_yaw, Eigen::Vector2d::Zero(), pd_yaw1);
    const auto p2 = truth_channel.received_power(led_pos, led_yaw, Eigen::Vector2d::Zero(), pd_yaw2);
    if (!p1 || !p2) continue;  // the turn took the light out of the field of view
    std::ostringstream csv;
    csv << kHeader << "r" << i << ",1.5,1.7,4e-5,2,1e-9,70," << format_double(yaw_to_heading_deg(led_yaw)) << ","
        << format_double(yaw_to_heading_deg(pd_yaw1)) << "," << format_double(*p1) << ","
        << format_double(yaw_to_heading_deg(led_yaw)) << "," << format_double(yaw_to_heading_deg(pd_yaw2)) << ","
        << format_double(*p2) << ",\n";
    const SolveRow row = parse_one(csv.str());
    EXPECT_DOUBLE_EQ(row.channel.k(), truth_channel.k());
    const TwoSampleSolution sol = TwoSampleSolver(row.channel).solve(row.measurement);
    ASSERT_EQ(sol.status, SolveStatus::ok) << sol.message;
    ASSERT_EQ(sol.method, TwoSampleMethod::rx_rotation);
    ASSERT_FALSE(sol.candidates.empty());
    EXPECT_LT((sol.candidates.front().position - led_pos).norm(), kPositionTolerance) << "draw " << i;
    ++solved;
  }
  EXPECT_GT(solved, kDraws / 2);  // most draws keep the light in view through the turn
}

TEST(SolveCsvRow, OptionalColumnsTakeTheirDocumentedDefaults) {
  const SolveRow row = parse_one(
      "tx_power_w,lambertian_order,rx_area_m2,rx_gain,tx_heading1_deg,rx_heading1_deg,rss1_w,"
      "tx_heading2_deg,rx_heading2_deg,rss2_w\n1,1,1e-4,1,180,0,1e-6,180,10,2e-6\n");
  EXPECT_EQ(row.channel.noise_w(), 0.0);
  EXPECT_EQ(row.channel.fov_rad(), kPi / 2.0);
  EXPECT_FALSE(row.measurement.range_change_m.has_value());
  EXPECT_DOUBLE_EQ(row.measurement.pd_yaw2, heading_deg_to_yaw(10.0));
}

TEST(SolveCsvRow, EachBadFieldIsRejectedByName) {
  const std::string good = "a,1,1,1e-4,1,0,60,180,0,1e-6,180,10,2e-6,";
  EXPECT_EQ(rejected_field(std::string(kHeader) + good), "");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,0,1,1e-4,1,0,60,180,0,1e-6,180,10,2e-6,"), "tx_power_w");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,-1,1e-4,1,0,60,180,0,1e-6,180,10,2e-6,"), "lambertian_order");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,1,1e-4,1,0,95,180,0,1e-6,180,10,2e-6,"), "rx_fov_deg");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,1,1e-4,1,0,60,180,0,nan,180,10,2e-6,"), "rss1_w");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,1,1e-4,1,0,60,180,0,1e-6,inf,10,2e-6,"), "tx_heading2_deg");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,1,1e-4,1,0,60,180,0,1e-6,180,10,2e-6,x"), "range_change_m");
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1,1,1e-4,1,0,60,180,0,1e-6,180,10"), "rss2_w");
}

TEST(SolveCsvRow, AChannelConstantThatOverflowsNamesAllFourFactors) {
  EXPECT_EQ(rejected_field(std::string(kHeader) + "a,1e200,1,1e200,1,0,60,180,0,1e-6,180,10,2e-6,"),
            "tx_power_w, rx_area_m2, rx_gain, lambertian_order");
}

TEST(SolveCsvColumns, AHeaderWithoutRequiredColumnsListsEveryMissingOne) {
  std::istringstream in("id,tx_power_w,lambertian_order,rx_area_m2,rx_gain,rss1_w,rss2_w\n");
  CsvReader reader(in, "rows.csv");
  try {
    solve_columns(reader);
    FAIL() << "no error for a header without headings";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(e.reason().find("tx_heading1_deg, rx_heading1_deg, tx_heading2_deg, rx_heading2_deg"), std::string::npos)
        << e.reason();
  }
}

}  // namespace
}  // namespace solve_csv_test
}  // namespace v2vlp::io
