// Every committed scenario loads in embedded SUMO, runs its 60 s of traffic with a small
// fleet, and has the motion it is there for (range changes, turns, continuous rotation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "v2vlp/sim_bridge/bridge.hpp"

namespace v2vlp::sim_bridge {
namespace {

struct Stats : BridgeSink {
  std::size_t vehicles = 0, samples = 0, beacons = 0;
  double max_abs_yaw_rate = 0.0;
  std::map<std::uint32_t, double> turned_rad;  // per station, integrated |yaw rate|
  double beacon_period = 0.05;
  void on_vehicle_appeared(const VehicleAppeared&) override { ++vehicles; }
  void on_beacon(const Beacon& b) override {
    ++beacons;
    max_abs_yaw_rate = std::max(max_abs_yaw_rate, std::abs(b.yaw_rate_rad_s));
    turned_rad[b.station_id] += std::abs(b.yaw_rate_rad_s) * beacon_period;
  }
  void on_photodiode_sample(const PhotodiodeSample&) override { ++samples; }
};

Stats run_scenario(const std::string& name, BridgeCounters* counters = nullptr) {
  LibsumoOptions o;
  o.sumocfg = std::string(V2VLP_SCENARIOS_DIR) + "/" + name + "/" + name + ".sumocfg";
  auto sumo = make_libsumo_simulation(o);
  Bridge bridge(*sumo, BridgeConfig{});
  Stats s;
  bridge.add_sink(s);
  bridge.run_until(1000.0, /*stop_when_empty=*/false);  // the .sumocfg's end stops it
  if (counters) *counters = bridge.counters();
  std::size_t turners = 0;
  for (const auto& [station, turned] : s.turned_rad) turners += turned > 1.2;
  std::printf("%s: %zu vehicles, %zu beacons, %zu samples, %zu turned > 70 deg, max |yaw rate| %.3f rad/s, "
              "%llu links occluded\n", name.c_str(), s.vehicles, s.beacons, s.samples, turners, s.max_abs_yaw_rate,
              static_cast<unsigned long long>(bridge.counters().optics.occluded));
  EXPECT_NEAR(sumo->time_s(), 60.0, 1e-9) << name << ": each scenario runs 60 s";
  return s;
}

// The demo runs in minutes because scenarios stay small.
constexpr std::size_t kMinVehicles = 10, kMaxVehicles = 30;

TEST(Scenarios, HighwayRunsSixtySecondsOfPlatoonsOnAStraightRoad) {
  const Stats s = run_scenario("highway");
  EXPECT_GE(s.vehicles, kMinVehicles);
  EXPECT_LE(s.vehicles, kMaxVehicles);
  EXPECT_GT(s.samples, 0u);
}

TEST(Scenarios, UrbanRunsSixtySecondsWithTurnsAtIntersections) {
  const Stats s = run_scenario("urban");
  EXPECT_GE(s.vehicles, kMinVehicles);
  EXPECT_LE(s.vehicles, kMaxVehicles);
  EXPECT_GT(s.samples, 0u);
  // A right-angle turn is pi/2 rad; most cars make at least one in 60 s.
  std::size_t turners = 0;
  for (const auto& [station, turned] : s.turned_rad) turners += turned > 1.2;
  EXPECT_GE(turners, s.vehicles / 2) << "cars that turned by more than ~70 deg";
}

TEST(Scenarios, RoundaboutRunsSixtySecondsOfContinuousRotation) {
  BridgeCounters c;
  const Stats s = run_scenario("roundabout", &c);
  EXPECT_GE(s.vehicles, kMinVehicles);
  EXPECT_LE(s.vehicles, kMaxVehicles);
  EXPECT_GT(s.samples, 0u);
  // On a 25 m ring at up to 8.3 m/s the yaw rate reaches ~0.3 rad/s.
  EXPECT_GT(s.max_abs_yaw_rate, 0.2);
  std::size_t turners = 0;
  for (const auto& [station, turned] : s.turned_rad) turners += turned > 1.2;
  EXPECT_GE(turners, s.vehicles / 2);
}

}  // namespace
}  // namespace v2vlp::sim_bridge
