#include "v2vlp/localization/angles.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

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

// The series stop at a^7 (sine) and a^6 (cosine): below 0.1 rad the first omitted term is at most
// 0.1^8 / 8! = 2.5e-13, plus a few ulp of rounding.
constexpr double kSmallAngleTol = 3e-13;

TEST(Angles, SmallAngleSinCosAgreesWithSinAndCosOnBothSidesOfItsSeriesLimit) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  std::vector<double> angles{0.0, -0.0, 1e-300, 1e-9, -1e-9, 0.0999999999, -0.0999999999, 0.1, -0.1, 2.5, -kPi};
  for (int i = 0; i < 10000; ++i) angles.push_back(u(rng));
  for (const double a : angles) {
    double s, c;
    small_angle_sin_cos(a, &s, &c);
    EXPECT_NEAR(s, std::sin(a), kSmallAngleTol) << a;
    EXPECT_NEAR(c, std::cos(a), kSmallAngleTol) << a;
  }
  double s, c;
  small_angle_sin_cos(std::nan(""), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << "a NaN angle stays NaN";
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
