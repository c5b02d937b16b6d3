#include "v2vlp/participants/replay_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rotation_scenario.hpp"

namespace replay_log_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("v2vlp_replay_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path / name) << text; }
};

const std::vector<VehicleConfig> kFleet = {test::front_sensor_vehicle(1), test::front_sensor_vehicle(2)};

bool has_error(const ReplayLog& log, const std::string& text) {
  for (const auto& e : log.errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

TEST(ReplayLog, MergesBothFilesInTimeOrderWithTheFleetsEmitters) {
  TempDir d;
  d.write("beacons.csv",
          "time_s,station_id,heading_deg,disp_forward_m,disp_left_m\n"
          "0.0,1,10,0,0\n0.0,2,190,0,0\n0.1,1,11,0.5,0\n");
  d.write("photodiode.csv",
          "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n"
          "0.0,1,0,2,0,1e-6\n0.05,2,0,1,0,2e-6\n");
  const ReplayLog log = read_replay_log(d.path.string(), kFleet);
  EXPECT_TRUE(log.errors.empty());
  ASSERT_EQ(log.events.size(), 5u);
  EXPECT_TRUE(log.events[0].is_beacon);
  EXPECT_TRUE(log.events[1].is_beacon);  // beacons before a sample of the same time
  EXPECT_FALSE(log.events[2].is_beacon);
  EXPECT_EQ(log.events[3].sample.rss_w, 2e-6);
  EXPECT_EQ(log.events[4].beacon.heading_deg, 11.0);
  EXPECT_FALSE(log.events[0].beacon.displacement_available());  // first row of a station
  EXPECT_TRUE(log.events[4].beacon.displacement_available());
  EXPECT_EQ(log.events[4].beacon.displacement_m, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(log.events[4].beacon.emitters.size(), 1u);
}

TEST(ReplayLog, ReportsMalformedRowsNamingFileLineAndFieldAndKeepsTheRest) {
  TempDir d;
  d.write("beacons.csv",
          "time_s,station_id,heading_deg,disp_forward_m,disp_left_m\n"
          "0.0,1,10,0,0\n"
          "0.1,1,400,0,0\n"     // line 3: heading out of range
          "0.2,9,10,0,0\n"      // line 4: not in the fleet
          "0.3,1,abc,0,0\n"     // line 5
          "0.4,1,12,0,0\n");
  d.write("photodiode.csv",
          "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n"
          "0.0,1,0,2,0,nan\n"   // line 2
          "0.1,1,0,2,0,1e-6\n");
  const ReplayLog log = read_replay_log(d.path.string(), kFleet);
  EXPECT_EQ(log.errors.size(), 4u);
  EXPECT_TRUE(has_error(log, "beacons.csv:3: field 'heading_deg'")) << ::testing::PrintToString(log.errors);
  EXPECT_TRUE(has_error(log, "beacons.csv:4: field 'station_id'")) << ::testing::PrintToString(log.errors);
  EXPECT_TRUE(has_error(log, "beacons.csv:5: field 'heading_deg'")) << ::testing::PrintToString(log.errors);
  EXPECT_TRUE(has_error(log, "photodiode.csv:2: field 'rss_w'")) << ::testing::PrintToString(log.errors);
  EXPECT_EQ(log.beacons, 2u);
  EXPECT_EQ(log.samples, 1u);
}

TEST(ReplayLog, AMissingFileOrColumnIsAnError) {
  TempDir d;
  EXPECT_THROW(read_replay_log(d.path.string(), kFleet), std::runtime_error);
  d.write("beacons.csv", "time_s,station_id,heading_deg,disp_forward_m\n");
  d.write("photodiode.csv", "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n");
  try {
    read_replay_log(d.path.string(), kFleet);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("disp_left_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace replay_log_test
