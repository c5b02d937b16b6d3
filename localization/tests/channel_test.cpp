#include "v2vlp/localization/channel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {
namespace {

// Closed-form values computed by hand to about 15 digits.
constexpr double kRelTol = 1e-13;

TEST(Channel, HalfPowerSemiAngleOf60DegreesIsLambertianOrderOne) {
  EXPECT_NEAR(Emitter::lambertian_order_from_half_angle(deg_to_rad(60.0)), 1.0, kRelTol);
  // 30 deg, the default tail light: -ln2 / ln(cos 30) = 4.8188...
  EXPECT_NEAR(Emitter::lambertian_order_from_half_angle(deg_to_rad(30.0)), 4.818841679, 1e-8);
  EXPECT_THROW(Emitter::lambertian_order_from_half_angle(0.0), std::invalid_argument);
  EXPECT_THROW(Emitter::lambertian_order_from_half_angle(kPi / 2), std::invalid_argument);
}

TEST(Channel, ConcentratorGainIsNSquaredOverSinSquaredFov) {
  EXPECT_NEAR(Detector::concentrator_gain(1.5, deg_to_rad(70.0)), 2.25 / std::pow(std::sin(deg_to_rad(70.0)), 2), kRelTol);
  EXPECT_THROW(Detector::concentrator_gain(1.5, 0.0), std::invalid_argument);
}

TEST(Channel, AlignedLinkAtOneMetreReceivesKPlusNoiseOffset) {
  const Emitter e{2.0, 3.0};
  const Detector d{1e-4, 2.0, deg_to_rad(60.0), 1e-9};
  const Channel ch(e, d);
  const double k = 2.0 * 1e-4 * 2.0 * 4.0 / (2.0 * kPi);
  EXPECT_NEAR(ch.k(), k, k * kRelTol);
  // LED at (1, 0) pointing west (yaw pi) towards the photodiode at the origin pointing east.
  const auto p = ch.received_power(Eigen::Vector2d(1, 0), kPi, Eigen::Vector2d(0, 0), 0.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(*p, k + 1e-9, k * kRelTol);
}

TEST(Channel, OffAxisLinkFollowsCosineToTheMTimesCosineOverDSquared) {
  const Channel ch = Channel::from_constants(1e-4, 2.5, 0.0, deg_to_rad(80.0));
  // Photodiode at the origin, boresight 10 deg; LED at bearing 30 deg, 4 m, boresight such that
  // phi = 25 deg: led_yaw = bearing + pi - phi.
  const double b = deg_to_rad(30.0);
  const Eigen::Vector2d led = 4.0 * Eigen::Vector2d(std::cos(b), std::sin(b));
  const auto p = ch.received_power(led, b + kPi - deg_to_rad(25.0), Eigen::Vector2d::Zero(), deg_to_rad(10.0));
  ASSERT_TRUE(p.has_value());
  const double expected = 1e-4 * std::pow(std::cos(deg_to_rad(25.0)), 2.5) * std::cos(deg_to_rad(20.0)) / 16.0;
  EXPECT_NEAR(*p, expected, expected * kRelTol);
}

TEST(Channel, NoLightOutsideTheFieldOfViewOrBehindTheLed) {
  const Channel ch = Channel::from_constants(1e-4, 1.0, 0.0, deg_to_rad(45.0));
  LinkAngles a;
  a.irradiance = 0.0;
  a.incidence = deg_to_rad(45.0);  // exactly at the edge: outside (open limit)
  EXPECT_FALSE(ch.received_power(2.0, a).has_value());
  a.incidence = deg_to_rad(44.999);
  EXPECT_TRUE(ch.received_power(2.0, a).has_value());
  a.irradiance = deg_to_rad(90.0);
  EXPECT_FALSE(ch.received_power(2.0, a).has_value());
  EXPECT_FALSE(ch.received_power(0.0, LinkAngles{}).has_value());
}

TEST(Channel, InvalidEmitterOrDetectorThrowsNamingTheField) {
  try {
    Channel(Emitter{-1.0, 1.0}, Detector{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("power_w"), std::string::npos);
  }
  EXPECT_THROW(Channel(Emitter{1.0, 0.0}, Detector{}), std::invalid_argument);
  EXPECT_THROW(Channel(Emitter{}, Detector{0.0, 1.0, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Channel(Emitter{}, Detector{1e-4, 1.0, 2.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Channel(Emitter{}, Detector{1e-4, 1.0, 1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(Channel::from_constants(std::nan(""), 1.0, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp

namespace v2vlp {
namespace {
TEST(Channel, ChannelConstantThatOverflowsThrowsEvenWhenEachFactorIsValid) {
  EXPECT_THROW(Channel(Emitter{1e200, 1.0}, Detector{1e200, 1e10, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Channel(Emitter{1e-200, 1.0}, Detector{1e-200, 1.0, 1.0, 0.0}), std::invalid_argument);
}
}  // namespace
}  // namespace v2vlp
