#include "v2vlp/io/fleet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "v2vlp/localization/angles.hpp"

namespace fleet_test {  // the file's own names: test files share unity batches
namespace {

using v2vlp::io::FleetError;
using v2vlp::io::read_fleet;

const char* kTwoVehicles = R"({"vehicles":[
  {"station_id":1,"length_m":4.5,"width_m":1.8,
   "emitters":[{"led_id":0,"power_w":2.0,"lambertian_order":1.0,"x_m":-2.25,"y_m":0.0,"boresight_deg":180.0},
               {"led_id":1,"power_w":1.0,"lambertian_order":4.8,"x_m":2.25,"y_m":0.7,"boresight_deg":350.0}],
   "detectors":[{"detector_id":0,"area_m2":1e-4,"gain":1.0,"noise_w":0.0,"fov_deg":80.0,"x_m":2.25,"y_m":0.0,"boresight_deg":0.0}]},
  {"station_id":7,
   "emitters":[],
   "detectors":[{"detector_id":3,"area_m2":4e-5,"fov_deg":90.0,"x_m":0.0,"y_m":-0.9,"boresight_deg":90.0}]}]})";

v2vlp::io::Fleet parse(const std::string& text) {
  std::istringstream in(text);
  return read_fleet(in, "FLEET.json");
}

// The FleetError of parsing text, or a failure when it parses.
FleetError error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const FleetError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return FleetError("", "", "");
}

// Degrees through radians and back: a few ulp of pi.
constexpr double kAngleTolerance = 1e-12;

TEST(Fleet, ReadsEveryFieldIntoTheVehicleConfig) {
  const auto fleet = parse(kTwoVehicles);
  ASSERT_EQ(fleet.vehicles.size(), 2u);
  const auto* v1 = fleet.find(1);
  ASSERT_NE(v1, nullptr);
  EXPECT_EQ(v1->length_m, 4.5);
  EXPECT_EQ(v1->width_m, 1.8);
  ASSERT_EQ(v1->emitters.size(), 2u);
  EXPECT_EQ(v1->emitters[0].emitter.power_w, 2.0);
  EXPECT_EQ(v1->emitters[0].mount, Eigen::Vector2d(-2.25, 0.0));
  const auto* d = v1->find_detector(0);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->detector.area_m2, 1e-4);
  EXPECT_NEAR(d->detector.fov_rad, v2vlp::deg_to_rad(80.0), kAngleTolerance);
  EXPECT_EQ(fleet.find(2), nullptr);
}

TEST(Fleet, BoresightDegreesClockwiseBecomeCounterClockwiseYawOffsets) {
  const auto fleet = parse(kTwoVehicles);
  // Tail light: 180 deg either way round.
  EXPECT_NEAR(std::abs(fleet.find(1)->emitters[0].boresight_rad), v2vlp::kPi, kAngleTolerance);
  // 350 deg clockwise = 10 deg to the left = +10 deg yaw.
  EXPECT_NEAR(fleet.find(1)->emitters[1].boresight_rad, v2vlp::deg_to_rad(10.0), kAngleTolerance);
  // A photodiode looking right (90 deg clockwise) has yaw offset -90 deg.
  EXPECT_NEAR(fleet.find(7)->detectors[0].boresight_rad, -v2vlp::kPi / 2.0, kAngleTolerance);
}

TEST(Fleet, OptionalFieldsTakeTheirDocumentedDefaults) {
  const auto fleet = parse(kTwoVehicles);  // kept: find() points into it
  const auto* v7 = fleet.find(7);
  ASSERT_NE(v7, nullptr);
  EXPECT_EQ(v7->length_m, 4.5);
  EXPECT_EQ(v7->width_m, 1.8);
  EXPECT_EQ(v7->detectors[0].detector.gain, 1.0);
  EXPECT_EQ(v7->detectors[0].detector.noise_w, 0.0);
  EXPECT_NO_THROW(v7->detectors[0].detector.validate());  // fov 90 deg is allowed, not one ulp above
}

TEST(Fleet, ErrorsNameTheSourceAndTheJsonPathOfTheField) {
  std::string bad = kTwoVehicles;
  bad.replace(bad.find("\"power_w\":1.0"), 13, "\"power_w\":-1.0");
  const FleetError e = error_of(bad);
  EXPECT_EQ(e.source(), "FLEET.json");
  EXPECT_EQ(e.path(), "vehicles[0].emitters[1].power_w");
  EXPECT_NE(std::string(e.what()).find("FLEET.json: vehicles[0].emitters[1].power_w: must be > 0"), std::string::npos)
      << e.what();
}

TEST(Fleet, RejectsMissingWrongTypedAndOutOfRangeFields) {
  EXPECT_EQ(error_of(R"({"vehicles":[{"emitters":[],"detectors":[]}]})").path(), "vehicles[0].station_id");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":-1,"emitters":[],"detectors":[]}]})").path(),
            "vehicles[0].station_id");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1.5,"emitters":[],"detectors":[]}]})").path(),
            "vehicles[0].station_id");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"emitters":{},"detectors":[]}]})").path(),
            "vehicles[0].emitters");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"emitters":[],"detectors":[
      {"detector_id":0,"area_m2":1e-4,"fov_deg":95,"x_m":0,"y_m":0,"boresight_deg":0}]}]})").path(),
            "vehicles[0].detectors[0].fov_deg");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"emitters":[
      {"led_id":0,"power_w":"2","lambertian_order":1,"x_m":0,"y_m":0,"boresight_deg":0}],"detectors":[]}]})").path(),
            "vehicles[0].emitters[0].power_w");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"emitters":[
      {"led_id":0,"power_w":2,"lambertian_order":0,"x_m":0,"y_m":0,"boresight_deg":0}],"detectors":[]}]})").path(),
            "vehicles[0].emitters[0].lambertian_order");
}

TEST(Fleet, RejectsDuplicateIds) {
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"emitters":[],"detectors":[]},
                                     {"station_id":1,"emitters":[],"detectors":[]}]})").path(),
            "vehicles[1].station_id");
  EXPECT_EQ(error_of(R"({"vehicles":[{"station_id":1,"detectors":[],"emitters":[
      {"led_id":4,"power_w":2,"lambertian_order":1,"x_m":0,"y_m":0,"boresight_deg":0},
      {"led_id":4,"power_w":2,"lambertian_order":1,"x_m":0,"y_m":0,"boresight_deg":0}]}]})").path(),
            "vehicles[0].emitters[1].led_id");
}

TEST(Fleet, MalformedJsonIsADocumentLevelErrorNamingTheSource) {
  const FleetError e = error_of(R"({"vehicles":[)");
  EXPECT_EQ(e.path(), "");
  EXPECT_NE(std::string(e.what()).find("FLEET.json: malformed JSON"), std::string::npos) << e.what();
  EXPECT_EQ(error_of(R"([1,2])").path(), "");
  EXPECT_EQ(error_of(R"({"cars":[]})").path(), "vehicles");
}

// Found by fuzz/fleet_json_fuzz: nlohmann throws out_of_range, not parse_error, for a number
// beyond double, and it escaped read_fleet (a crash of the reading process).
TEST(Fleet, ANumberBeyondTheRangeOfDoubleIsADocumentLevelErrorNotACrash) {
  const FleetError e = error_of(R"({"vehicles":[{"station_id":1,"length_m":1e3010,"emitters":[],"detectors":[]}]})");
  EXPECT_EQ(e.source(), "FLEET.json");
  EXPECT_EQ(e.path(), "");
  EXPECT_NE(std::string(e.what()).find("1e3010"), std::string::npos) << e.what();
}

TEST(Fleet, AnOptionalRoofDetectorIsReadWithItsHeight) {
  const auto fleet = parse(R"({"vehicles":[{"station_id":1,"emitters":[],
    "detectors":[{"detector_id":0,"area_m2":1e-4,"fov_deg":70,"x_m":2,"y_m":0,"boresight_deg":0}],
    "roof":{"detector_id":10,"area_m2":4e-5,"gain":2.5,"fov_deg":70,"height_m":1.45}},
    {"station_id":2,"emitters":[],"detectors":[]}]})");
  const auto* v1 = fleet.find(1);
  ASSERT_TRUE(v1 && v1->roof);
  EXPECT_EQ(v1->roof->detector_id, 10u);
  EXPECT_EQ(v1->roof->detector.area_m2, 4e-5);
  EXPECT_EQ(v1->roof->detector.gain, 2.5);
  EXPECT_NEAR(v1->roof->detector.fov_rad, v2vlp::deg_to_rad(70.0), kAngleTolerance);
  EXPECT_EQ(v1->roof->height_m, 1.45);
  EXPECT_FALSE(fleet.find(2)->roof.has_value());
}

TEST(Fleet, ARoofDetectorNeedsItsOwnIdAndAHeight) {
  const std::string head = R"({"vehicles":[{"station_id":1,"emitters":[],
    "detectors":[{"detector_id":0,"area_m2":1e-4,"fov_deg":70,"x_m":2,"y_m":0,"boresight_deg":0}],"roof":)";
  EXPECT_EQ(error_of(head + R"({"detector_id":0,"area_m2":4e-5,"fov_deg":70,"height_m":1.5}}]})").path(),
            "vehicles[0].roof.detector_id");
  EXPECT_EQ(error_of(head + R"({"detector_id":9,"area_m2":4e-5,"fov_deg":70}}]})").path(), "vehicles[0].roof.height_m");
  EXPECT_EQ(error_of(head + R"({"detector_id":9,"area_m2":4e-5,"fov_deg":95,"height_m":1.5}}]})").path(),
            "vehicles[0].roof.fov_deg");
  EXPECT_EQ(error_of(head + R"(7}]})").path(), "vehicles[0].roof");
}

TEST(Fleet, AMissingFileIsAnErrorNamingIt) {
  try {
    v2vlp::io::read_fleet_file("no/such/FLEET.json");
    FAIL() << "no error";
  } catch (const FleetError& e) {
    EXPECT_EQ(e.source(), "no/such/FLEET.json");
  }
}

}  // namespace
}  // namespace fleet_test
