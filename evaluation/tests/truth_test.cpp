// Ground-truth interpolation: linear in position, circular in heading (across 359 -> 1 deg),
// and no truth outside a station's span or inside a gap.
#include "v2vlp/evaluation/truth.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::evaluation {
namespace truth_test {  // the file's own names: test files share unity batches
namespace {

// Linear interpolation of a few metres and radians in double precision.
constexpr double kRounding = 1e-12;

// These tracks have samples 1 s apart; the default gap (0.5 s) would call that a gap.
TruthTrajectories::Options one_second_samples() {
  TruthTrajectories::Options o;
  o.max_gap_s = 1.5;
  return o;
}

std::vector<TruthRow> rows(const std::string& csv) {
  std::istringstream in(csv);
  const auto t = read_truth(in, "truth.csv");
  EXPECT_TRUE(t.errors.empty());
  return t.rows;
}

TEST(TruthTrajectories, InterpolatesThePositionLinearlyInTime) {
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "0,7,0,0,90\n1,7,10,-4,90\n"), one_second_samples());
  const auto at = truth.at(7, 0.25);
  ASSERT_EQ(at.status, TruthTrajectories::Status::ok);
  EXPECT_NEAR(at.pose.position.x(), 2.5, kRounding);
  EXPECT_NEAR(at.pose.position.y(), -1.0, kRounding);
  EXPECT_NEAR(at.pose.yaw, 0.0, kRounding);  // heading 90 deg = east = yaw 0
}

TEST(TruthTrajectories, InterpolatesTheHeadingTheShortWayAcrossNorth) {
  // 359 deg -> 1 deg is a 2 deg turn through north, not 358 deg back through south.
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "0,1,0,0,359\n1,1,0,0,1\n"), one_second_samples());
  const auto mid = truth.at(1, 0.5);
  ASSERT_EQ(mid.status, TruthTrajectories::Status::ok);
  EXPECT_NEAR(angle_diff(mid.pose.yaw, kPi / 2.0), 0.0, kRounding);  // heading 0 = north
  const auto quarter = truth.at(1, 0.25);
  EXPECT_NEAR(angle_diff(heading_deg_to_yaw(359.5), quarter.pose.yaw), 0.0, kRounding);
}

TEST(TruthTrajectories, InterpolatesTheYawTheShortWayAcrossWest) {
  // Headings 269 -> 271 deg are yaws -179 -> +179 deg: the yaw wraps at west, not at north.
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "0,1,0,0,269\n1,1,0,0,271\n"), one_second_samples());
  const auto mid = truth.at(1, 0.5);
  ASSERT_EQ(mid.status, TruthTrajectories::Status::ok);
  EXPECT_NEAR(angle_diff(mid.pose.yaw, kPi), 0.0, kRounding);  // heading 270 = west
  EXPECT_NEAR(angle_diff(heading_deg_to_yaw(269.5), truth.at(1, 0.25).pose.yaw), 0.0, kRounding);
}

TEST(TruthTrajectories, HasNoTruthOutsideTheSpanOrForAnUnknownStation) {
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "1,1,0,0,0\n2,1,1,0,0\n"), one_second_samples());
  EXPECT_EQ(truth.at(1, 0.5).status, TruthTrajectories::Status::outside_span);
  EXPECT_EQ(truth.at(1, 2.5).status, TruthTrajectories::Status::outside_span);
  EXPECT_EQ(truth.at(9, 1.5).status, TruthTrajectories::Status::unknown_station);
  EXPECT_EQ(truth.at(1, 1.0).status, TruthTrajectories::Status::ok);
  EXPECT_EQ(truth.at(1, 2.0).status, TruthTrajectories::Status::ok);
}

TEST(TruthTrajectories, AcceptsTimesWithinTheToleranceOfTheSpanEnds) {
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "1,1,0,0,0\n2,1,1,0,0\n"), one_second_samples());
  const auto late = truth.at(1, 2.0 + 5e-7);  // inside the default 1e-6 s
  ASSERT_EQ(late.status, TruthTrajectories::Status::ok);
  EXPECT_NEAR(late.pose.position.x(), 1.0, kRounding);
  EXPECT_EQ(truth.at(1, 2.0 + 5e-6).status, TruthTrajectories::Status::outside_span);
}

TEST(TruthTrajectories, DoesNotInterpolateAcrossAGapButKeepsItsEnds) {
  // Samples 0.1 s apart, then a 2 s hole (a teleport): wider than the default 0.5 s gap.
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "0,1,0,0,0\n0.1,1,0,1,0\n2.1,1,0,21,0\n2.2,1,0,22,0\n"));
  EXPECT_EQ(truth.at(1, 1.0).status, TruthTrajectories::Status::in_gap);
  EXPECT_EQ(truth.at(1, 0.1).status, TruthTrajectories::Status::ok);
  const auto after = truth.at(1, 2.1);
  ASSERT_EQ(after.status, TruthTrajectories::Status::ok);
  EXPECT_NEAR(after.pose.position.y(), 21.0, kRounding);
  EXPECT_EQ(truth.at(1, 0.05).status, TruthTrajectories::Status::ok);
}

TEST(TruthTrajectories, SortsRowsThatArriveOutOfOrder) {
  const TruthTrajectories truth(rows("time_s,station_id,east_m,north_m,heading_deg\n"
                                     "1,1,10,0,0\n0,1,0,0,0\n"), one_second_samples());
  EXPECT_NEAR(truth.at(1, 0.5).pose.position.x(), 5.0, kRounding);
}

TEST(TruthTrajectories, RejectsANonPositiveGapAtConstruction) {
  TruthTrajectories::Options o;
  o.max_gap_s = 0.0;
  EXPECT_THROW(TruthTrajectories({}, o), std::invalid_argument);
}

}  // namespace
}  // namespace truth_test
}  // namespace v2vlp::evaluation
