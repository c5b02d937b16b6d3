#include "v2vlp/sim_bridge/sumo_pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {
namespace {

// The hand-computed cases below are exact up to a few ulps of sin/cos of multiples of 90 deg.
constexpr double kTolM = 1e-12;
constexpr double kTolRad = 1e-12;

struct Case {
  double angle_deg;
  double front_x, front_y;
  double centre_x, centre_y;  // by hand: length/2 = 2 m behind the bumper
  double yaw;                 // by hand: pi/2 - angle
};

TEST(SumoToCentrePose, PutsTheCentreHalfALengthBehindTheBumperAlongTheHeading) {
  const double s = 2.0 / std::sqrt(2.0);
  const Case cases[] = {
      {0.0, 10.0, 20.0, 10.0, 18.0, kPi / 2},       // north: centre to the south
      {90.0, 10.0, 20.0, 8.0, 20.0, 0.0},           // east: centre to the west
      {180.0, 10.0, 20.0, 10.0, 22.0, -kPi / 2},    // south
      {270.0, 10.0, 20.0, 12.0, 20.0, kPi},         // west: yaw pi, not -pi
      {45.0, 0.0, 0.0, -s, -s, kPi / 4},            // north-east
      {-90.0, 0.0, 0.0, 2.0, 0.0, kPi},             // SUMO may report negative angles: west
      {450.0, 0.0, 0.0, -2.0, 0.0, 0.0},            // and beyond 360: east
  };
  for (const Case& c : cases) {
    const Pose2 p = sumo_to_centre_pose({c.front_x, c.front_y}, c.angle_deg, 4.0);
    EXPECT_NEAR(p.position.x(), c.centre_x, kTolM) << "angle " << c.angle_deg;
    EXPECT_NEAR(p.position.y(), c.centre_y, kTolM) << "angle " << c.angle_deg;
    EXPECT_NEAR(angle_diff(c.yaw, p.yaw), 0.0, kTolRad) << "angle " << c.angle_deg;
  }
}

TEST(SumoToCentrePose, ConvertsAnglesNearNorthAcrossTheWrap) {
  // 359 deg (1 deg west of north) and 1 deg (east of north) lie 2 deg apart in yaw.
  const Pose2 a = sumo_to_centre_pose({0.0, 0.0}, 359.0, 4.5);
  const Pose2 b = sumo_to_centre_pose({0.0, 0.0}, 1.0, 4.5);
  EXPECT_NEAR(a.yaw, kPi / 2 + deg_to_rad(1.0), kTolRad);
  EXPECT_NEAR(b.yaw, kPi / 2 - deg_to_rad(1.0), kTolRad);
  EXPECT_NEAR(angle_diff(a.yaw, b.yaw), -deg_to_rad(2.0), kTolRad);
  // 1 deg east of north: the centre is 2.25 m behind, slightly to the west.
  EXPECT_NEAR(b.position.x(), -2.25 * std::sin(deg_to_rad(1.0)), kTolM);
  EXPECT_NEAR(b.position.y(), -2.25 * std::cos(deg_to_rad(1.0)), kTolM);
}

TEST(SumoToCentrePose, IsUndoneByCentreToFrontBumper) {
  for (double angle = -720.0; angle <= 720.0; angle += 7.3) {
    const Eigen::Vector2d front(123.4, -56.7);
    const Pose2 p = sumo_to_centre_pose(front, angle, 4.5);
    EXPECT_NEAR((centre_to_front_bumper(p, 4.5) - front).norm(), 0.0, 1e-9) << angle;  // 1e-9: |front| ~ 100 m
    EXPECT_NEAR(angle_diff(deg_to_rad(yaw_to_heading_deg(p.yaw)), deg_to_rad(angle)), 0.0, kTolRad) << angle;
  }
}

TEST(SumoToCentrePose, RejectsNonFiniteInputAndNonPositiveLength) {
  EXPECT_THROW(sumo_to_centre_pose({NAN, 0.0}, 0.0, 4.5), std::invalid_argument);
  EXPECT_THROW(sumo_to_centre_pose({0.0, 0.0}, INFINITY, 4.5), std::invalid_argument);
  EXPECT_THROW(sumo_to_centre_pose({0.0, 0.0}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(sumo_to_centre_pose({0.0, 0.0}, 0.0, NAN), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp::sim_bridge
