#include "v2vlp/sim_bridge/fleets.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {
namespace {

constexpr double kTol = 1e-12;  // values computed from the same closed forms

VehicleDescription passenger() { return {"car0", "car", "passenger", 4.5, 1.8}; }

TEST(DefaultVehicleConfig, GivesAPassengerCarTwoTailLightsAndTwoHeadlightsAtItsCorners) {
  const VehicleConfig c = default_vehicle_config(FleetKind::single, passenger(), 7);
  EXPECT_EQ(c.station_id, 7u);
  ASSERT_EQ(c.emitters.size(), 4u);
  // m = -ln 2 / ln cos(semi-angle): 30 deg -> 4.818, 20 deg -> 11.143 (by hand).
  const double m30 = -std::log(2.0) / std::log(std::cos(deg_to_rad(30.0)));
  const double m20 = -std::log(2.0) / std::log(std::cos(deg_to_rad(20.0)));
  EXPECT_NEAR(m30, 4.8188, 1e-4);
  EXPECT_NEAR(m20, 11.1434, 1e-4);
  for (std::uint32_t id : {0u, 1u}) {
    const MountedEmitter* e = c.find_emitter(id);
    ASSERT_NE(e, nullptr);
    EXPECT_DOUBLE_EQ(e->emitter.power_w, 1.0);
    EXPECT_NEAR(e->emitter.lambertian_order, m30, kTol);
    EXPECT_DOUBLE_EQ(e->mount.x(), -2.25);
    EXPECT_DOUBLE_EQ(std::abs(e->mount.y()), 0.7);
    EXPECT_DOUBLE_EQ(e->boresight_rad, kPi);
  }
  for (std::uint32_t id : {2u, 3u}) {
    const MountedEmitter* e = c.find_emitter(id);
    ASSERT_NE(e, nullptr);
    EXPECT_DOUBLE_EQ(e->emitter.power_w, 2.0);
    EXPECT_NEAR(e->emitter.lambertian_order, m20, kTol);
    EXPECT_DOUBLE_EQ(e->mount.x(), 2.25);
    EXPECT_DOUBLE_EQ(std::abs(e->mount.y()), 0.7);
    EXPECT_DOUBLE_EQ(e->boresight_rad, 0.0);
  }
  EXPECT_LT(c.find_emitter(0)->mount.y(), 0.0);  // right tail light
  EXPECT_GT(c.find_emitter(1)->mount.y(), 0.0);
}

TEST(DefaultVehicleConfig, GivesTheSingleFleetOnePhotodiodeFrontAndRear) {
  const VehicleConfig c = default_vehicle_config(FleetKind::single, passenger(), 1);
  ASSERT_EQ(c.detectors.size(), 2u);
  const double fov = deg_to_rad(70.0);
  const double gain = 1.5 * 1.5 / (std::sin(fov) * std::sin(fov));  // n^2 / sin^2(FoV) = 2.548
  for (const MountedDetector& d : c.detectors) {
    EXPECT_DOUBLE_EQ(d.detector.area_m2, 39.7e-6);
    EXPECT_NEAR(d.detector.fov_rad, fov, kTol);
    EXPECT_NEAR(d.detector.gain, gain, 1e-12);
    EXPECT_DOUBLE_EQ(d.mount.y(), 0.0);
  }
  EXPECT_DOUBLE_EQ(c.find_detector(0)->mount.x(), 2.25);
  EXPECT_DOUBLE_EQ(c.find_detector(0)->boresight_rad, 0.0);
  EXPECT_DOUBLE_EQ(c.find_detector(1)->mount.x(), -2.25);
  EXPECT_DOUBLE_EQ(c.find_detector(1)->boresight_rad, kPi);
}

TEST(DefaultVehicleConfig, GivesTheMultifaceFleetThreeFacesFrontAndRear) {
  const VehicleConfig c = default_vehicle_config(FleetKind::multiface, passenger(), 1);
  ASSERT_EQ(c.detectors.size(), 6u);
  const double f = deg_to_rad(35.0);
  const double expected[6] = {-f, 0.0, f, kPi - f, kPi, -kPi + f};
  for (std::uint32_t i = 0; i < 6; ++i) {
    const MountedDetector* d = c.find_detector(i);
    ASSERT_NE(d, nullptr);
    EXPECT_NEAR(angle_diff(expected[i], d->boresight_rad), 0.0, kTol) << i;
    EXPECT_DOUBLE_EQ(d->mount.x(), i < 3 ? 2.25 : -2.25) << i;
  }
}

TEST(DefaultVehicleConfig, PutsLightsOfOtherClassesInsetFromTheSides) {
  const VehicleConfig c = default_vehicle_config(FleetKind::single, {"t0", "truck", "truck", 12.0, 2.5}, 1);
  EXPECT_DOUBLE_EQ(std::abs(c.find_emitter(0)->mount.y()), 1.25 - 0.2);
  EXPECT_DOUBLE_EQ(c.find_emitter(0)->mount.x(), -6.0);
}

TEST(DefaultVehicleConfig, RejectsANonPositiveSizeNamingTheField) {
  try {
    default_vehicle_config(FleetKind::single, {"bad", "car", "passenger", 0.0, 1.8}, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("length_m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(default_vehicle_config(FleetKind::single, {"bad", "car", "passenger", 4.5, NAN}, 1),
               std::invalid_argument);
}

TEST(ParseFleetKind, AcceptsTheTwoFleetsAndRejectsOthers) {
  EXPECT_EQ(parse_fleet_kind("single"), FleetKind::single);
  EXPECT_EQ(parse_fleet_kind("multiface"), FleetKind::multiface);
  EXPECT_THROW(parse_fleet_kind("Single"), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp::sim_bridge
