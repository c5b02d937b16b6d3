#include "v2vlp/sim_bridge/csv_sink.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "v2vlp/io/fleet.hpp"
#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BoresightDegrees, AreClockwiseLikeTheHeadingAndRoundTrip) {
  EXPECT_DOUBLE_EQ(boresight_yaw_to_deg(kPi), 180.0);  // tail light
  EXPECT_DOUBLE_EQ(boresight_yaw_to_deg(0.0), 0.0);
  EXPECT_NEAR(boresight_yaw_to_deg(deg_to_rad(35.0)), 325.0, 1e-12);  // a face turned left: 35 deg anticlockwise
  for (double deg = 0.0; deg < 360.0; deg += 1.0)
    EXPECT_NEAR(boresight_yaw_to_deg(boresight_deg_to_yaw(deg)), deg, 1e-9);
}

TEST(CsvSink, WritesTheReplayFilesWithTheirExactHeaders) {
  const auto dir = std::filesystem::temp_directory_path() / ("v2vlp_csv_sink_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    CsvSink sink(dir.string());
    VehicleAppeared a;
    a.time_s = 0.05;
    a.station_id = 1;
    a.description = {"veh.0", "car", "passenger", 4.5, 1.8};
    a.config = default_vehicle_config(FleetKind::single, a.description, 1);
    sink.on_vehicle_appeared(a);
    Beacon b;
    b.time_s = 0.1;
    b.station_id = 1;
    b.heading_deg = 359.5;
    b.displacement_valid = true;
    b.disp_forward_m = 1.25;
    b.disp_left_m = -0.01;
    b.heading_sigma_deg = 0.71;
    b.disp_sigma_m = 0.001;
    sink.on_beacon(b);
    Beacon first_after_teleport = b;
    first_after_teleport.time_s = 0.15;
    first_after_teleport.displacement_valid = false;
    sink.on_beacon(first_after_teleport);
    sink.on_photodiode_sample({0.11, 2, 0, 1, 1, 3.5e-8, 3.4e-8});
    GroundTruth g;
    g.time_s = 0.1;
    g.station_id = 1;
    g.pose.position = {10.0, -2.0};
    g.heading_deg = 90.0;
    sink.on_ground_truth(g);
    sink.on_gnss_fix({0.1, 1, 11.25, -3.5, 1.5});
    sink.on_vehicle_disappeared({2.0, 1, "veh.0", DisappearReason::arrived});
    sink.finish();
  }
  EXPECT_EQ(slurp(dir / "beacons.csv"),
            "time_s,station_id,heading_deg,disp_forward_m,disp_left_m,heading_std_deg,disp_std_m\n"
            "0.100000,1,359.5,1.25,-0.01,0.71,0.001\n"
            "0.150000,1,359.5,0,0,0.71,-1\n");
  EXPECT_EQ(slurp(dir / "photodiode.csv"),
            "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n0.110000,2,0,1,1,3.5e-08\n");
  EXPECT_EQ(slurp(dir / "truth.csv"), "time_s,station_id,east_m,north_m,heading_deg\n0.100000,1,10,-2,90\n");
  EXPECT_EQ(slurp(dir / "gnss.csv"), "time_s,station_id,east_m,north_m\n0.100000,1,11.25,-3.5\n");
  EXPECT_EQ(slurp(dir / "stations.csv"),
            "station_id,sumo_id,vehicle_type,vehicle_class,appeared_s,disappeared_s\n1,veh.0,car,passenger,0.05,2\n");
  const auto fleet = nlohmann::json::parse(slurp(dir / "fleet.json"));
  ASSERT_EQ(fleet.at("vehicles").size(), 1u);
  const auto& v = fleet["vehicles"][0];
  EXPECT_EQ(v.at("station_id"), 1);
  EXPECT_DOUBLE_EQ(v.at("length_m").get<double>(), 4.5);
  ASSERT_EQ(v.at("emitters").size(), 4u);
  EXPECT_DOUBLE_EQ(v["emitters"][0].at("boresight_deg").get<double>(), 180.0);
  EXPECT_DOUBLE_EQ(v["emitters"][0].at("x_m").get<double>(), -2.25);
  EXPECT_DOUBLE_EQ(v["emitters"][0].at("power_w").get<double>(), 1.0);
  ASSERT_EQ(v.at("detectors").size(), 2u);
  EXPECT_NEAR(v["detectors"][0].at("fov_deg").get<double>(), 70.0, 1e-12);
  EXPECT_DOUBLE_EQ(v["detectors"][0].at("area_m2").get<double>(), 39.7e-6);
  for (const char* key : {"detector_id", "gain", "noise_w", "y_m", "boresight_deg"})
    EXPECT_TRUE(v["detectors"][0].contains(key)) << key;
  std::filesystem::remove_all(dir);
}

TEST(FleetJson, IsReadBackByTheFleetReaderAsTheSameVehicles) {
  // Both fleets, including multiface boresights at +-35 deg that a sign slip would swap.
  std::vector<VehicleConfig> written;
  written.push_back(default_vehicle_config(FleetKind::single, {"a", "car", "passenger", 4.5, 1.8}, 1));
  written.push_back(default_vehicle_config(FleetKind::multiface, {"b", "car", "passenger", 4.2, 1.7}, 2));
  std::istringstream in(fleet_json(written));
  const io::Fleet read = io::read_fleet(in, "fleet.json");
  ASSERT_EQ(read.vehicles.size(), written.size());
  constexpr double kTol = 1e-12;  // JSON keeps 17 significant digits; angles pass through degrees
  for (std::size_t i = 0; i < written.size(); ++i) {
    const VehicleConfig& w = written[i];
    const VehicleConfig* r = read.find(w.station_id);
    ASSERT_NE(r, nullptr);
    EXPECT_DOUBLE_EQ(r->length_m, w.length_m);
    ASSERT_EQ(r->emitters.size(), w.emitters.size());
    ASSERT_EQ(r->detectors.size(), w.detectors.size());
    for (const MountedEmitter& e : w.emitters) {
      const MountedEmitter* re = r->find_emitter(e.led_id);
      ASSERT_NE(re, nullptr);
      EXPECT_NEAR((re->mount - e.mount).norm(), 0.0, kTol);
      EXPECT_NEAR(angle_diff(re->boresight_rad, e.boresight_rad), 0.0, kTol);
      EXPECT_DOUBLE_EQ(re->emitter.power_w, e.emitter.power_w);
      EXPECT_NEAR(re->emitter.lambertian_order, e.emitter.lambertian_order, kTol);
    }
    for (const MountedDetector& d : w.detectors) {
      const MountedDetector* rd = r->find_detector(d.detector_id);
      ASSERT_NE(rd, nullptr);
      EXPECT_NEAR((rd->mount - d.mount).norm(), 0.0, kTol);
      EXPECT_NEAR(angle_diff(rd->boresight_rad, d.boresight_rad), 0.0, kTol) << "detector " << d.detector_id;
      EXPECT_DOUBLE_EQ(rd->detector.area_m2, d.detector.area_m2);
      EXPECT_NEAR(rd->detector.gain, d.detector.gain, kTol);
      EXPECT_NEAR(rd->detector.fov_rad, d.detector.fov_rad, kTol);
    }
  }
}

TEST(CsvSink, NamesTheDirectoryItCannotCreate) {
  try {
    CsvSink sink("/proc/v2vlp_cannot_be_here");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("v2vlp_cannot_be_here"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace v2vlp::sim_bridge
