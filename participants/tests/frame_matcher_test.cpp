#include "v2vlp/participants/frame_matcher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rotation_scenario.hpp"
#include "v2vlp/localization/angles.hpp"

namespace frame_matcher_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;

// Interpolated yaws are a few double operations on values of order pi: 1e-12 rad is ~1000 ulp.
constexpr double kYawTolerance = 1e-12;
// Odometry sums a handful of metre-sized displacements.
constexpr double kOdometryTolerance = 1e-12;

constexpr std::uint32_t kEgo = 1, kNeighbour = 2;

BeaconData beacon(std::uint32_t station, double t, double heading_deg, Eigen::Vector2d disp = Eigen::Vector2d::Zero(),
                  double disp_std = 0.0) {
  return make_beacon(test::front_sensor_vehicle(station), t, heading_deg, disp, disp_std);
}

PhotodiodeData sample(double t, double rss = 1e-6, std::uint32_t tx = kNeighbour, std::uint32_t led = 0,
                      std::uint32_t rx = kEgo, std::uint32_t detector = 0) {
  return {rx, detector, tx, led, t, rss};
}

// A matcher that collects its log lines.
struct Fixture {
  std::vector<std::string> log;
  FrameMatcher matcher{test::front_sensor_vehicle(kEgo), FrameMatcherOptions{},
                       [this](const std::string& line) { log.push_back(line); }};
};

TEST(FrameMatcher, InterpolatesTheNeighboursHeadingAcrossNorthTheShortWayRound) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 90.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 90.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 359.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 1.0));
  for (const auto& [t, heading] : {std::pair{0.025, 359.5}, std::pair{0.05, 0.0}, std::pair{0.075, 0.5}}) {
    const auto m = f.matcher.add_sample(sample(t));
    ASSERT_EQ(m.size(), 1u) << t;
    EXPECT_NEAR(angle_diff(m[0].tx_yaw, heading_deg_to_yaw(heading)), 0.0, kYawTolerance) << t;
    EXPECT_NEAR(angle_diff(m[0].rx_yaw, heading_deg_to_yaw(90.0)), 0.0, kYawTolerance) << t;
  }
  EXPECT_EQ(f.matcher.stats().rejected_total(), 0u);
}

TEST(FrameMatcher, InterpolatesTheEgoHeadingAcrossNorthTheSameWay) {
  Fixture f;
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 180.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 180.0));
  f.matcher.add_beacon(beacon(kEgo, 0.0, 2.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 358.0));
  const auto m = f.matcher.add_sample(sample(0.075));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(angle_diff(m[0].rx_yaw, heading_deg_to_yaw(359.0)), 0.0, kYawTolerance);
}

TEST(FrameMatcher, ASampleNewerThanTheBeaconsWaitsForTheBeaconsThatBracketIt) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 20.0));
  EXPECT_TRUE(f.matcher.add_sample(sample(0.04)).empty());
  EXPECT_EQ(f.matcher.pending(), 1u);
  EXPECT_TRUE(f.matcher.add_beacon(beacon(kNeighbour, 0.1, 30.0)).empty());  // the ego's bracket is still open
  const auto m = f.matcher.add_beacon(beacon(kEgo, 0.1, 10.0));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(angle_diff(m[0].tx_yaw, heading_deg_to_yaw(24.0)), 0.0, kYawTolerance);
  EXPECT_EQ(f.matcher.pending(), 0u);
  EXPECT_EQ(f.matcher.stats().samples_matched, 1u);
}

TEST(FrameMatcher, EachBeaconCompletesTheWaitingSamplesItClosesInTheirArrivalOrder) {
  constexpr std::uint32_t kOther = 3;
  Fixture f;
  for (std::uint32_t st : {kEgo, kNeighbour, kOther}) f.matcher.add_beacon(beacon(st, 0.0, 10.0));
  // Samples of both neighbours, interleaved, waiting for the ego's bracket and their own.
  for (double t : {0.01, 0.02, 0.03}) {
    f.matcher.add_sample(sample(t, 1e-6, kNeighbour));
    f.matcher.add_sample(sample(t, 1e-6, kOther));
  }
  EXPECT_EQ(f.matcher.pending(), 6u);
  // The three samples of `tx` at 0.01, 0.02, 0.03 s, oldest first.
  const auto expect_three_of = [](const std::vector<MatchedSample>& m, std::uint32_t tx) {
    ASSERT_EQ(m.size(), 3u);
    for (std::size_t i = 0; i < m.size(); ++i) {
      EXPECT_EQ(m[i].tx_station_id, tx);
      EXPECT_DOUBLE_EQ(m[i].time_s, 0.01 * static_cast<double>(i + 1));
    }
  };
  EXPECT_TRUE(f.matcher.add_beacon(beacon(kNeighbour, 0.05, 20.0)).empty()) << "the ego's bracket is still open";
  // The ego's beacon closes every bracket but kOther's: kNeighbour's samples.
  expect_three_of(f.matcher.add_beacon(beacon(kEgo, 0.05, 10.0)), kNeighbour);
  EXPECT_EQ(f.matcher.pending(), 3u);
  // A neighbour's beacon completes only that neighbour's samples, in order; the others wait on.
  f.matcher.add_sample(sample(0.06, 1e-6, kNeighbour));
  EXPECT_TRUE(f.matcher.add_beacon(beacon(kNeighbour, 0.1, 20.0)).empty()) << "0.06 waits for the ego's next beacon";
  const auto by_other = f.matcher.add_beacon(beacon(kOther, 0.05, 30.0));
  expect_three_of(by_other, kOther);
  for (std::size_t i = 0; i < by_other.size(); ++i)
    EXPECT_NEAR(angle_diff(by_other[i].tx_yaw, heading_deg_to_yaw(10.0 + 20.0 * (i + 1) / 5.0)), 0.0, kYawTolerance);
  EXPECT_EQ(f.matcher.pending(), 1u);
  const auto last = f.matcher.add_beacon(beacon(kEgo, 0.1, 10.0));
  ASSERT_EQ(last.size(), 1u);
  EXPECT_DOUBLE_EQ(last[0].time_s, 0.06);
  EXPECT_EQ(f.matcher.pending(), 0u);
  EXPECT_EQ(f.matcher.stats().samples_matched, 7u);
}

TEST(FrameMatcher, RejectsASampleWhoseBeaconBracketIsWiderThanTheGap) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 20.0));
  f.matcher.add_beacon(beacon(kEgo, 1.0, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 1.0, 20.0));  // 1 s > max_beacon_gap_s = 0.5 s
  EXPECT_TRUE(f.matcher.add_sample(sample(0.5)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::gap), 1u);
  // A sample that waited for the late beacon is rejected the same way once it arrives.
  f.matcher.add_beacon(beacon(kNeighbour, 1.1, 20.0));
  EXPECT_TRUE(f.matcher.add_sample(sample(1.05)).empty());
  EXPECT_TRUE(f.matcher.add_beacon(beacon(kEgo, 2.0, 10.0)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::gap), 2u);
}

TEST(FrameMatcher, DropsASampleThatWaitedLongerThanMaxWait) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 20.0));
  f.matcher.add_sample(sample(0.05));
  f.matcher.add_sample(sample(0.05 + f.matcher.options().max_wait_s + 0.01));
  EXPECT_EQ(f.matcher.stats().count(RejectReason::gap), 1u);
  EXPECT_EQ(f.matcher.pending(), 1u);
}

TEST(FrameMatcher, RejectsSamplesOlderThanTheHistoryAsStale) {
  Fixture f;
  for (int k = 0; k <= 50; ++k) {  // 5 s of beacons, history 3 s
    f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 10.0));
    f.matcher.add_beacon(beacon(kNeighbour, 0.1 * k, 20.0));
  }
  EXPECT_TRUE(f.matcher.add_sample(sample(1.0)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::stale), 1u);
  EXPECT_EQ(f.matcher.add_sample(sample(4.95)).size(), 1u);
}

TEST(FrameMatcher, RejectsOutOfOrderAndDuplicateSamplesPerLink) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 20.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 20.0));
  EXPECT_EQ(f.matcher.add_sample(sample(0.06)).size(), 1u);
  EXPECT_TRUE(f.matcher.add_sample(sample(0.06)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.04)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::duplicate), 1u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::out_of_order), 1u);
  // The good samples around them still pass.
  EXPECT_EQ(f.matcher.add_sample(sample(0.08)).size(), 1u);
  EXPECT_EQ(f.matcher.stats().samples_matched, 2u);
}

TEST(FrameMatcher, RejectsOutOfOrderAndDuplicateBeaconsPerStation) {
  Fixture f;
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 20.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 25.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 25.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 25.0));  // another station's time line
  EXPECT_EQ(f.matcher.stats().count(RejectReason::duplicate), 1u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::out_of_order), 1u);
  EXPECT_EQ(f.matcher.stats().beacons_accepted, 2u);
}

TEST(FrameMatcher, TracksANeighbourThatAppearsDisappearsAndReturns) {
  Fixture f;
  auto tick = [&](double t, bool neighbour_present) {
    f.matcher.add_beacon(beacon(kEgo, t, 0.0));
    if (neighbour_present) f.matcher.add_beacon(beacon(kNeighbour, t, 180.0, Eigen::Vector2d::Zero(), 0.0));
  };
  tick(0.0, false);
  tick(0.1, false);
  EXPECT_TRUE(f.matcher.add_sample(sample(0.05)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::unknown_neighbour), 1u);
  EXPECT_TRUE(f.matcher.neighbours().empty());

  for (int k = 2; k <= 10; ++k) tick(0.1 * k, true);  // appears at 0.2 s
  EXPECT_EQ(f.matcher.neighbours(), std::vector<std::uint32_t>{kNeighbour});
  const auto first = f.matcher.add_sample(sample(0.55));
  ASSERT_EQ(first.size(), 1u);

  for (int k = 11; k <= 50; ++k) tick(0.1 * k, false);  // gone for 4 s > history_s
  EXPECT_TRUE(f.matcher.neighbours().empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(4.95)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::unknown_neighbour), 2u);

  for (int k = 51; k <= 53; ++k) tick(0.1 * k, true);  // back
  const auto again = f.matcher.add_sample(sample(5.25));
  ASSERT_EQ(again.size(), 1u);
  // A new odometry chain: the two sightings' odometry must not be compared.
  EXPECT_NE(again[0].tx_segment, first[0].tx_segment);
}

TEST(FrameMatcher, ReportsANeighbourWhoseBeaconsStoppedOnceAndForgetsAllOfIt) {
  Fixture f;
  for (int k = 0; k <= 10; ++k) {
    f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
    f.matcher.add_beacon(beacon(kNeighbour, 0.1 * k, 180.0));
  }
  ASSERT_EQ(f.matcher.add_sample(sample(0.55)).size(), 1u);
  EXPECT_TRUE(f.matcher.take_ended().empty());
  // Judged by the ego's clock: its beacons go on, the neighbour's stopped at 1.0 s.
  for (int k = 11; k <= 40; ++k) f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
  EXPECT_EQ(f.matcher.neighbours(), std::vector<std::uint32_t>{kNeighbour}) << "4.0 s - 1.0 s is not > history_s";
  f.matcher.add_beacon(beacon(kEgo, 4.1, 0.0));
  EXPECT_TRUE(f.matcher.neighbours().empty());
  const auto ended = f.matcher.take_ended();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].station_id, kNeighbour);
  EXPECT_EQ(ended[0].reason, FrameMatcher::EndReason::expired);
  EXPECT_EQ(f.matcher.stats().neighbours_expired, 1u);
  EXPECT_TRUE(f.matcher.take_ended().empty()) << "reported once";
  // Its link was forgotten too: a late duplicate of its sample finds no neighbour.
  EXPECT_TRUE(f.matcher.add_sample(sample(0.55)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::unknown_neighbour), 1u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::duplicate), 0u);
}

TEST(FrameMatcher, ForgetsANeighbourThatLeftAndTakesItsNextBeaconsAsAFreshOnes) {
  Fixture f;
  for (int k = 0; k <= 3; ++k) {
    f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
    f.matcher.add_beacon(beacon(kNeighbour, 0.1 * k, 180.0));
  }
  const auto first = f.matcher.add_sample(sample(0.15));
  ASSERT_EQ(first.size(), 1u);
  EXPECT_FALSE(f.matcher.forget(kEgo)) << "the ego's beacons are the reference clock";
  EXPECT_TRUE(f.matcher.forget(kNeighbour));
  EXPECT_FALSE(f.matcher.forget(kNeighbour));
  EXPECT_TRUE(f.matcher.neighbours().empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.25)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::unknown_neighbour), 1u);
  for (int k = 4; k <= 5; ++k) {
    f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
    f.matcher.add_beacon(beacon(kNeighbour, 0.1 * k, 180.0));
  }
  const auto again = f.matcher.add_sample(sample(0.45));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_NE(again[0].tx_segment, first[0].tx_segment);
  EXPECT_TRUE(f.matcher.take_ended().empty()) << "forget() is the caller's own";
}

TEST(FrameMatcher, ANeighbourBeaconFarFromTheEgosClockIsStale) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 10.0, 0.0));
  f.matcher.add_beacon(beacon(kNeighbour, 6.9, 0.0));   // 3.1 s behind
  f.matcher.add_beacon(beacon(kNeighbour, 13.1, 0.0));  // 3.1 s ahead: another clock
  EXPECT_EQ(f.matcher.stats().count(RejectReason::stale), 2u);
  f.matcher.add_beacon(beacon(kNeighbour, 7.1, 0.0));
  EXPECT_EQ(f.matcher.stats().beacons_accepted, 2u);
}

// A restarted clock: the ego's beacons (and its samples) jump back by more than history_s; the
// jump is taken once the next beacon continues from it, and everything restarts.
TEST(FrameMatcher, RestartsEverythingWhenTheEgosClockJumpsBackAndTheNextBeaconConfirmsIt) {
  Fixture f;
  auto tick = [&](double t) {
    f.matcher.add_beacon(beacon(kEgo, t, 0.0));
    return f.matcher.add_beacon(beacon(kNeighbour, t, 180.0));
  };
  for (int k = 0; k <= 10; ++k) tick(100.0 + 0.1 * k);
  ASSERT_EQ(f.matcher.add_sample(sample(100.55)).size(), 1u);
  tick(90.0);  // the ego's jumped beacon waits; the neighbour's is far from the ego's clock
  EXPECT_EQ(f.matcher.stats().time_resets, 0u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::stale), 1u);
  EXPECT_TRUE(f.matcher.add_sample(sample(90.05)).empty());  // older than its link's last by > history_s
  EXPECT_EQ(f.matcher.stats().count(RejectReason::stale), 2u);
  tick(90.1);
  EXPECT_EQ(f.matcher.stats().time_resets, 1u);
  const auto ended = f.matcher.take_ended();
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].station_id, kEgo);
  EXPECT_EQ(ended[0].reason, FrameMatcher::EndReason::time_reset);
  tick(90.2);
  EXPECT_EQ(f.matcher.add_sample(sample(90.15)).size(), 1u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::out_of_order), 0u);
  EXPECT_EQ(std::count_if(f.log.begin(), f.log.end(),
                          [](const std::string& l) { return l.find("station 1's clock jumped back") != std::string::npos; }),
            1);
}

TEST(FrameMatcher, AnEgoBeaconOlderThanTheHistoryFollowedByTheOldTimeLineIsALateStraggler) {
  Fixture f;
  for (int k = 0; k <= 50; ++k) {
    f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
    f.matcher.add_beacon(beacon(kNeighbour, 0.1 * k, 180.0));
  }
  f.matcher.add_beacon(beacon(kEgo, 1.0, 0.0));  // 4 s late
  f.matcher.add_beacon(beacon(kEgo, 5.1, 0.0));
  f.matcher.add_beacon(beacon(kNeighbour, 5.1, 180.0));
  EXPECT_EQ(f.matcher.stats().time_resets, 0u);
  EXPECT_EQ(f.matcher.stats().count(RejectReason::stale), 1u);
  EXPECT_EQ(f.matcher.add_sample(sample(5.05)).size(), 1u);
  EXPECT_TRUE(f.matcher.take_ended().empty());
}

TEST(FrameMatcher, ASmallJumpBackStaysOutOfOrderUntilTheTimeCatchesUp) {
  Fixture f;
  for (int k = 0; k <= 20; ++k) f.matcher.add_beacon(beacon(kEgo, 0.1 * k, 0.0));
  f.matcher.add_beacon(beacon(kEgo, 1.0, 0.0));  // 1 s back: not more than history_s
  f.matcher.add_beacon(beacon(kEgo, 1.1, 0.0));
  EXPECT_EQ(f.matcher.stats().count(RejectReason::out_of_order), 2u);
  EXPECT_EQ(f.matcher.stats().time_resets, 0u);
}

TEST(FrameMatcher, IntegratesDisplacementsInTheBodyFrameOfThePreviousBeacon) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 0.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 0.0));
  f.matcher.add_beacon(beacon(kEgo, 0.2, 0.0));
  // The neighbour heads east (yaw 0), moves 1 m forward, turns north, moves 1 m forward (north).
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 90.0, {0.0, 0.0}, -1.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 0.0, {1.0, 0.0}));
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 0.0, {1.0, 0.0}));
  const auto m1 = f.matcher.add_sample(sample(0.1));
  const auto m2 = f.matcher.add_sample(sample(0.15));
  ASSERT_EQ(m1.size(), 1u);
  ASSERT_EQ(m2.size(), 1u);
  EXPECT_NEAR((m1[0].tx_odometry - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, kOdometryTolerance);
  EXPECT_NEAR((m2[0].tx_odometry - Eigen::Vector2d(1.0, 0.5)).norm(), 0.0, kOdometryTolerance);
  EXPECT_EQ(m1[0].tx_segment, m2[0].tx_segment);
  EXPECT_NE(m1[0].tx_segment, 0u);
}

// The odometry between two beacons is the later one's displacement, turned into world axes by
// the earlier one's compass reading: each sample names that beacon (its time and yaw), so that
// R(-yaw) gives the declared body-frame displacement back, free of the interpolated heading. At
// a beacon's own time the odometry came through the interval before it; a chain's first beacon
// frames what follows it; with no odometry there is no frame.
TEST(FrameMatcher, NamesTheBeaconWhoseCompassTurnedEachSamplesOdometry) {
  Fixture f;
  for (double t : {0.0, 0.1, 0.2, 0.3}) f.matcher.add_beacon(beacon(kEgo, t, 0.0));
  const Eigen::Vector2d d1(1.0, 0.1), d2(1.2, -0.2);
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 350.0, {0.0, 0.0}, -1.0));  // the chain starts here
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 5.0, d1));                  // across north
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 30.0, d2));
  f.matcher.add_beacon(beacon(kNeighbour, 0.3, 40.0, {0.0, 0.0}, -1.0));  // the chain breaks
  struct Expected {
    double t, frame_time_s, frame_heading_deg, ego_frame_time_s;
  };
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  std::vector<MatchedSample> got;
  // The ego's beacons declare zero displacements: one chain, framed the same way.
  for (const Expected& e : {Expected{0.0, 0.0, 350.0, 0.0}, Expected{0.05, 0.0, 350.0, 0.0},
                            Expected{0.1, 0.0, 350.0, 0.0}, Expected{0.15, 0.1, 5.0, 0.1},
                            Expected{0.2, 0.1, 5.0, 0.1}, Expected{0.25, kNone, 0.0, 0.2}}) {
    const auto m = f.matcher.add_sample(sample(e.t));
    ASSERT_EQ(m.size(), 1u) << e.t;
    got.push_back(m[0]);
    EXPECT_EQ(m[0].rx_odometry_frame_time_s, e.ego_frame_time_s) << e.t;
    if (std::isnan(e.frame_time_s)) {
      EXPECT_TRUE(std::isnan(m[0].tx_odometry_frame_time_s)) << e.t;
      continue;
    }
    EXPECT_EQ(m[0].tx_odometry_frame_time_s, e.frame_time_s) << e.t;
    EXPECT_NEAR(angle_diff(m[0].tx_odometry_frame_yaw, heading_deg_to_yaw(e.frame_heading_deg)), 0.0, kYawTolerance)
        << e.t;
  }
  // Turned back by its frame's yaw, the odometry between two samples of one interval is the
  // declared displacement's share. The yaw interpolated at the start of the step from 0.15 s
  // (17.5 deg) would turn that one 12.5 deg off.
  const auto body_step = [&](int from, int to) -> Eigen::Vector2d {
    return Pose2{Eigen::Vector2d::Zero(), got[to].tx_odometry_frame_yaw}.rotation().transpose() *
           (got[to].tx_odometry - got[from].tx_odometry);
  };
  EXPECT_NEAR((body_step(0, 1) - 0.5 * d1).norm(), 0.0, kOdometryTolerance);
  EXPECT_NEAR((body_step(1, 2) - 0.5 * d1).norm(), 0.0, kOdometryTolerance);
  EXPECT_NEAR((body_step(2, 3) - 0.5 * d2).norm(), 0.0, kOdometryTolerance);
  EXPECT_NEAR((body_step(3, 4) - 0.5 * d2).norm(), 0.0, kOdometryTolerance);
}

// Each sample lists both vehicles' beacons since the previous sample of its neighbour that the
// matcher completed (at or after that time, before its own): those a gap in the light hides
// from the estimator. The first sample has no previous one.
TEST(FrameMatcher, ListsTheBeaconsSinceTheNeighboursPreviousSample) {
  Fixture f;
  for (double t : {0.0, 0.1, 0.2, 0.3, 0.4}) f.matcher.add_beacon(beacon(kEgo, t, 0.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.05, 0.0, {0.0, 0.0}, -1.0));
  for (double t : {0.15, 0.25, 0.35}) f.matcher.add_beacon(beacon(kNeighbour, t, 10.0 * t, {0.5, 0.0}));
  const auto first = f.matcher.add_sample(sample(0.1));
  const auto after_gap = f.matcher.add_sample(sample(0.3));
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(after_gap.size(), 1u);
  EXPECT_TRUE(std::isnan(first[0].beacons_since_s));
  EXPECT_TRUE(first[0].tx_beacons.empty() && first[0].rx_beacons.empty());
  EXPECT_EQ(after_gap[0].beacons_since_s, 0.1);
  const auto times = [](const std::vector<MatchedSample::Beacon>& bs) {
    std::vector<double> t;
    for (const auto& b : bs) t.push_back(b.time_s);
    return t;
  };
  EXPECT_EQ(times(after_gap[0].rx_beacons), (std::vector<double>{0.1, 0.2}));  // at 0.1 too: the frame after it
  EXPECT_EQ(times(after_gap[0].tx_beacons), (std::vector<double>{0.15, 0.25}));
  // As recorded: the yaw and the odometry a window splits the step with.
  const MatchedSample::Beacon& b = after_gap[0].tx_beacons[1];
  EXPECT_NEAR(angle_diff(b.yaw, heading_deg_to_yaw(2.5)), 0.0, kYawTolerance);
  EXPECT_EQ(b.segment, after_gap[0].tx_segment);
  const Eigen::Vector2d at_015 = Pose2{Eigen::Vector2d::Zero(), heading_deg_to_yaw(0.0)}.to_world({0.5, 0.0});
  const Eigen::Vector2d at_025 = at_015 + Pose2{Eigen::Vector2d::Zero(), heading_deg_to_yaw(1.5)}.to_world({0.5, 0.0});
  EXPECT_NEAR((b.odometry - at_025).norm(), 0.0, kOdometryTolerance);
}

TEST(FrameMatcher, AccumulatesTheDeclaredOdometryVarianceAlongTheChain) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 0.0, {0.0, 0.0}, -1.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 0.0, {1.0, 0.0}, 0.002));
  f.matcher.add_beacon(beacon(kEgo, 0.2, 0.0, {1.0, 0.0}, 0.002));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 0.0, {0.0, 0.0}, -1.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 0.0, {1.0, 0.0}, 0.001));
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 0.0, {1.0, 0.0}, 0.003));
  const auto m0 = f.matcher.add_sample(sample(0.0));
  const auto m1 = f.matcher.add_sample(sample(0.15));
  const auto m2 = f.matcher.add_sample(sample(0.2));
  ASSERT_EQ(m0.size(), 1u);
  ASSERT_EQ(m1.size(), 1u);
  ASSERT_EQ(m2.size(), 1u);
  // Sums of a few squares of millimetres: rounding only.
  constexpr double kVarianceTolerance = 1e-18;
  EXPECT_NEAR(m0[0].tx_odometry_variance, 0.0, kVarianceTolerance);  // the chain starts here
  EXPECT_NEAR(m1[0].tx_odometry_variance, 1e-6 + 0.5 * 9e-6, kVarianceTolerance);  // half-way through the second
  EXPECT_NEAR(m2[0].tx_odometry_variance, 1e-6 + 9e-6, kVarianceTolerance);
  EXPECT_NEAR(m1[0].rx_odometry_variance, 4e-6 + 0.5 * 4e-6, kVarianceTolerance);
  EXPECT_NEAR(m2[0].rx_odometry_variance, 8e-6, kVarianceTolerance);
}

// A vehicle driving a curve, its beacons summing an odometer as the bridge's do; the matcher
// gets them all, or every second one lost: the odometry of the samples must be the same (issue
// 5: radio loss). Without the odometer the lost beacons' displacements are simply missing.
TEST(FrameMatcher, WithAnOdometerALostBeaconLosesNoOdometry) {
  struct Sent {
    BeaconData with_odometer, without;
  };
  std::vector<Sent> sent;
  Eigen::Vector2d odometer = Eigen::Vector2d::Zero();
  double variance = 0.0, heading = 80.0;
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.05 * k;
    const Eigen::Vector2d disp = k == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(0.6 + 0.01 * k, 0.02 * k);
    const double std_m = k == 0 ? -1.0 : 0.001 * k;
    if (k > 0) {
      odometer += Pose2{Eigen::Vector2d::Zero(), heading_deg_to_yaw(heading)}.to_world(disp);
      variance += std_m * std_m;
    }
    heading = wrap_360(heading + (k == 0 ? 0.0 : 7.0));  // turning right, across 90 deg
    Sent s{beacon(kNeighbour, t, heading, disp, std_m), beacon(kNeighbour, t, heading, disp, std_m)};
    s.with_odometer.odometer_m = odometer;
    s.with_odometer.odometer_variance_m2 = variance;
    s.with_odometer.odometer_epoch = 1;
    sent.push_back(s);
  }
  struct Got {
    Eigen::Vector2d odometry;
    double variance;
  };
  const auto run = [&](bool lose_odd, bool odometer) {
    Fixture f;
    for (int k = 0; k <= 8; ++k) f.matcher.add_beacon(beacon(kEgo, 0.05 * k, 0.0));
    for (int k = 0; k <= 8; ++k)
      if (!lose_odd || k % 2 == 0) f.matcher.add_beacon(odometer ? sent[k].with_odometer : sent[k].without);
    std::vector<Got> got;
    for (int k = 0; k <= 8; k += 2) {
      const auto m = f.matcher.add_sample(sample(0.05 * k));
      EXPECT_EQ(m.size(), 1u) << k;
      if (!m.empty()) got.push_back({m[0].tx_odometry, m[0].tx_odometry_variance});
    }
    return got;
  };
  const auto all = run(false, true), lossy = run(true, true), lossy_without = run(true, false);
  ASSERT_EQ(all.size(), 5u);
  ASSERT_EQ(lossy.size(), 5u);
  // Sums of a few metre-sized vectors and millimetre variances: rounding only.
  constexpr double kVarianceTolerance = 1e-18;
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_NEAR((lossy[i].odometry - all[i].odometry).norm(), 0.0, kOdometryTolerance) << i;
    EXPECT_NEAR(lossy[i].variance, all[i].variance, kVarianceTolerance) << i;
  }
  // The displacement chain alone puts the samples metres off (half the path is missing).
  EXPECT_GT((lossy_without.back().odometry - all.back().odometry).norm(), 1.0);
}

TEST(FrameMatcher, AnOdometerOfAnotherEpochRestartsTheChainAtThatBeacon) {
  Fixture f;
  for (double t : {0.0, 0.05, 0.1}) f.matcher.add_beacon(beacon(kEgo, t, 0.0));
  BeaconData b0 = beacon(kNeighbour, 0.0, 0.0, {0.0, 0.0}, -1.0), b1 = beacon(kNeighbour, 0.05, 0.0, {0.5, 0.0}, 0.001),
             b2 = beacon(kNeighbour, 0.1, 0.0, {0.5, 0.0}, 0.001);
  b0.odometer_variance_m2 = 0.0;
  b0.odometer_epoch = 1;
  b1.odometer_m = {0.5, 0.0};
  b1.odometer_variance_m2 = 1e-6;
  b1.odometer_epoch = 1;
  // A teleport between b1 and b2: the sender's odometer restarted (epoch 2) and b2 has no
  // displacement either.
  b2.displacement_std_m = -1.0;
  b2.odometer_m = {0.0, 0.0};
  b2.odometer_variance_m2 = 0.0;
  b2.odometer_epoch = 2;
  for (const auto& b : {b0, b1, b2}) f.matcher.add_beacon(b);
  const auto first = f.matcher.add_sample(sample(0.025));
  const auto across = f.matcher.add_sample(sample(0.075));
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(across.size(), 1u);
  EXPECT_NE(first[0].tx_segment, 0u);
  EXPECT_EQ(across[0].tx_segment, 0u) << "no odometry across the restart";
}

TEST(FrameMatcher, ABeaconWithoutDisplacementBreaksTheOdometryChain) {
  Fixture f;
  for (double t : {0.0, 0.1, 0.2}) f.matcher.add_beacon(beacon(kEgo, t, 0.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 0.0, {0.0, 0.0}, -1.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 0.0, {0.0, 0.0}, -1.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.2, 0.0, {0.3, 0.0}, 0.01));
  const auto no_odometry = f.matcher.add_sample(sample(0.05));
  const auto new_chain = f.matcher.add_sample(sample(0.15));
  ASSERT_EQ(no_odometry.size(), 1u);
  ASSERT_EQ(new_chain.size(), 1u);
  EXPECT_EQ(no_odometry[0].tx_segment, 0u);  // heading is known, odometry is not
  EXPECT_NE(new_chain[0].tx_segment, 0u);
}

TEST(FrameMatcher, CountsEveryKindOfBadInputAndKeepsTheGoodOnes) {
  Fixture f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 10.0));
  f.matcher.add_beacon(beacon(kNeighbour, nan, 20.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, inf));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 360.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 360.1));  // CAM "unavailable"
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, -0.5));
  BeaconData bad_led = beacon(kNeighbour, 0.0, 20.0);
  bad_led.emitters.push_back(bad_led.emitters.front());
  bad_led.emitters.back().led_id = 5;
  bad_led.emitters.back().emitter.power_w = 0.0;
  f.matcher.add_beacon(bad_led);  // accepted, without LED 5
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 20.0));

  EXPECT_TRUE(f.matcher.add_sample(sample(0.01, nan)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.02, -1e-9)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.03, 0.0)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.04, 1e-6, kNeighbour, 5)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.05, 1e-6, kNeighbour, 0, kEgo, 9)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.06, 1e-6, kNeighbour, 0, 3)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.07, 1e-6, kEgo)).empty());
  EXPECT_EQ(f.matcher.add_sample(sample(0.08)).size(), 1u);

  const InputStats& s = f.matcher.stats();
  EXPECT_EQ(s.count(RejectReason::non_finite), 3u);  // NaN time, inf heading, NaN rss
  EXPECT_EQ(s.count(RejectReason::heading_out_of_range), 3u);
  EXPECT_EQ(s.count(RejectReason::non_positive), 3u);  // LED power 0, rss < 0, rss = 0
  EXPECT_EQ(s.count(RejectReason::unknown_emitter), 1u);
  EXPECT_EQ(s.count(RejectReason::unknown_detector), 1u);
  EXPECT_EQ(s.count(RejectReason::wrong_receiver), 1u);
  EXPECT_EQ(s.count(RejectReason::unknown_neighbour), 1u);  // its own light
  EXPECT_EQ(s.beacons_accepted, 4u);
  EXPECT_EQ(s.samples_matched, 1u);
}

TEST(FrameMatcher, RejectsSamplesBeforeTheEgoHasAnyHeading) {
  Fixture f;
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 20.0));
  EXPECT_TRUE(f.matcher.add_sample(sample(0.0)).empty());
  EXPECT_EQ(f.matcher.stats().count(RejectReason::no_own_heading), 1u);
}

TEST(FrameMatcher, LogsOncePerReasonAndStation) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  for (int i = 0; i < 100; ++i) f.matcher.add_sample(sample(0.001 * i, -1.0));
  for (int i = 0; i < 100; ++i) f.matcher.add_sample(sample(0.001 * i, -1.0, 3));
  EXPECT_EQ(f.matcher.stats().count(RejectReason::non_positive), 200u);
  ASSERT_EQ(f.log.size(), 2u);  // one per station, the default interval (10 s) not yet over
  EXPECT_NE(f.log[0].find("non_positive"), std::string::npos) << f.log[0];
  EXPECT_NE(f.log[0].find("station 2"), std::string::npos) << f.log[0];
  EXPECT_NE(f.log[1].find("station 3"), std::string::npos) << f.log[1];
}

TEST(RejectLog, RepeatsAtMostOncePerIntervalWithTheNumberSuppressed) {
  std::vector<std::string> lines;
  double now = 0.0;
  RejectLog log([&](const std::string& l) { lines.push_back(l); }, 10.0, [&] { return now; });
  for (int i = 0; i < 5; ++i) log.report(RejectReason::stale, 7, "x");
  EXPECT_EQ(lines.size(), 1u);
  now = 10.5;
  log.report(RejectReason::stale, 7, "x");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find("4 more"), std::string::npos) << lines[1];
  log.report(RejectReason::gap, 7, "x");  // another reason: its own first line
  EXPECT_EQ(lines.size(), 3u);
}

TEST(FrameMatcher, InvalidOptionsThrowNamingTheField) {
  FrameMatcherOptions o;
  o.max_beacon_gap_s = 0.0;
  try {
    FrameMatcher m(test::front_sensor_vehicle(kEgo), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_beacon_gap_s"), std::string::npos);
  }
  VehicleConfig bad = test::front_sensor_vehicle(kEgo);
  bad.detectors[0].detector.area_m2 = -1.0;
  EXPECT_THROW(FrameMatcher(bad, FrameMatcherOptions{}), std::invalid_argument);
}

// Found by fuzz/frame_matcher_fuzz: an LED whose power and order are each valid but whose channel
// constant K = P_t A g (m+1) / 2pi with the ego's photodiode underflows (a subnormal power) or
// overflows was matched, and the estimator's Channel then threw out of the localization service.
TEST(FrameMatcher, RefusesAnLedWhoseChannelConstantUnderOrOverflowsAndKeepsTheOthers) {
  Fixture f;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 10.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 10.0));
  BeaconData b = beacon(kNeighbour, 0.0, 20.0);
  b.emitters.push_back(b.emitters.front());
  b.emitters.back().led_id = 5;
  b.emitters.back().emitter.power_w = 1e-320;  // > 0, but K underflows to 0
  b.emitters.push_back(b.emitters.front());
  b.emitters.back().led_id = 6;
  b.emitters.back().emitter.power_w = 1e300;  // finite, but K overflows to inf
  b.emitters.back().emitter.lambertian_order = 1e300;
  f.matcher.add_beacon(b);
  f.matcher.add_beacon(beacon(kNeighbour, 0.1, 20.0));
  b.time_s = 0.2;  // the next beacon lists them again
  f.matcher.add_beacon(b);
  f.matcher.add_beacon(beacon(kEgo, 0.2, 10.0));

  EXPECT_TRUE(f.matcher.add_sample(sample(0.15, 1e-6, kNeighbour, 5)).empty());
  EXPECT_TRUE(f.matcher.add_sample(sample(0.16, 1e-6, kNeighbour, 6)).empty());
  const auto matched = f.matcher.add_sample(sample(0.17, 1e-6, kNeighbour, 0));
  ASSERT_EQ(matched.size(), 1u);
  EXPECT_NO_THROW((void)Channel(matched[0].emitter.emitter, matched[0].detector.detector));

  const InputStats& s = f.matcher.stats();
  EXPECT_EQ(s.count(RejectReason::non_positive), 2u);  // LED 5 in both of its beacons
  EXPECT_EQ(s.count(RejectReason::non_finite), 2u);    // LED 6 likewise
  EXPECT_EQ(s.count(RejectReason::unknown_emitter), 2u);
  EXPECT_EQ(s.beacons_accepted, 6u);  // the beacons themselves are kept
}

// Found by fuzz/frame_matcher_fuzz: finite but huge displacements (1e308 m) made the integrated
// odometry infinite; a matched sample then carried an infinite position into the estimators (and
// their "did the link move" test, inf - inf = NaN, passed).
TEST(FrameMatcher, AnOdometryThatWouldOverflowIsDroppedAndTheSamplesKeepFiniteOdometry) {
  Fixture f;
  constexpr double kHuge = 1e308;
  f.matcher.add_beacon(beacon(kEgo, 0.0, 90.0));
  f.matcher.add_beacon(beacon(kEgo, 0.1, 90.0, {kHuge, 0.0}, 0.01));  // 1e308 east: finite
  f.matcher.add_beacon(beacon(kEgo, 0.2, 90.0, {kHuge, 0.0}, 0.01));  // 2e308: overflows
  f.matcher.add_beacon(beacon(kEgo, 0.3, 90.0, {1.0, 0.0}, 0.01));    // the chain restarts
  f.matcher.add_beacon(beacon(kNeighbour, 0.0, 270.0));
  f.matcher.add_beacon(beacon(kNeighbour, 0.3, 270.0));
  EXPECT_EQ(f.matcher.stats().count(RejectReason::non_finite), 1u);
  EXPECT_EQ(f.matcher.stats().beacons_accepted, 6u);  // the headings are kept

  for (const double t : {0.05, 0.15, 0.25}) {
    const auto m = f.matcher.add_sample(sample(t));
    ASSERT_EQ(m.size(), 1u) << t;
    EXPECT_TRUE(m[0].rx_odometry.allFinite()) << t;
    EXPECT_EQ(m[0].rx_segment == 0, t == 0.15) << t;  // no odometry across the overflowing step only
  }
}

}  // namespace
}  // namespace frame_matcher_test
