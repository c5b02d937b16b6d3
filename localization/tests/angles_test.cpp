#include "v2vlp/localization/angles.hpp"

#include <gtest/gtest.h>

#include <random>

namespace v2vlp {
namespace {

// Conversions are a handful of flops on values of order pi: a few ulp of 2*pi.
constexpr double kAngleTol = 1e-14;

TEST(Angles, HeadingNorthEastSouthWestMapToTheirYaws) {
  EXPECT_NEAR(heading_deg_to_yaw(0.0), kPi / 2, kAngleTol);    // north
  EXPECT_NEAR(heading_deg_to_yaw(90.0), 0.0, kAngleTol);       // east
  EXPECT_NEAR(heading_deg_to_yaw(180.0), -kPi / 2, kAngleTol); // south
  EXPECT_NEAR(heading_deg_to_yaw(270.0), kPi, kAngleTol);      // west, wrapped to +pi
  EXPECT_NEAR(heading_deg_to_yaw(360.0), kPi / 2, kAngleTol);
  EXPECT_NEAR(heading_deg_to_yaw(-90.0), kPi, kAngleTol);
}

TEST(Angles, YawToHeadingIsTheInverseOverRandomHeadings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 360.0);
  for (int i = 0; i < 10000; ++i) {
    const double h = u(rng);
    const double back = yaw_to_heading_deg(heading_deg_to_yaw(h));
    EXPECT_NEAR(std::remainder(back - h, 360.0), 0.0, 1e-11) << h;
    EXPECT_GE(back, 0.0);
    EXPECT_LT(back, 360.0);
  }
}

TEST(Angles, WrapPiKeepsPiAndMapsMinusPiToPi) {
  EXPECT_EQ(wrap_pi(kPi), kPi);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, kAngleTol);
  EXPECT_NEAR(wrap_pi(3 * kPi), kPi, kAngleTol);
  EXPECT_NEAR(wrap_pi(2 * kPi + 0.25), 0.25, kAngleTol);
  EXPECT_NEAR(wrap_pi(-2 * kPi - 0.25), -0.25, kAngleTol);
  EXPECT_EQ(wrap_pi(0.5), 0.5);
}

TEST(Angles, RotationAcrossNorthFrom359To1DegreeIsTwoDegreesNotMinus358) {
  const double a = heading_deg_to_yaw(359.0), b = heading_deg_to_yaw(1.0);
  // Clockwise heading change of +2 deg is a yaw change of -2 deg.
  EXPECT_NEAR(angle_diff(a, b), deg_to_rad(-2.0), kAngleTol);
  EXPECT_NEAR(angle_diff(b, a), deg_to_rad(2.0), kAngleTol);
}

TEST(Angles, Wrap360StaysInHalfOpenRange) {
  EXPECT_EQ(wrap_360(360.0), 0.0);
  EXPECT_EQ(wrap_360(-1.0), 359.0);
  EXPECT_EQ(wrap_360(721.0), 1.0);
  EXPECT_LT(wrap_360(-1e-18), 360.0);
}

}  // namespace
}  // namespace v2vlp
