// Every committed scenario loads in embedded SUMO, runs its 60 s of traffic with a small
// fleet, and has the motion it is there for (range changes, turns, continuous rotation).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "v2vlp/io/light_map.hpp"
#include "v2vlp/localization/fixed_lights.hpp"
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

// The tunnel's ceiling lights, read as the demo reads them, seen by the passenger cars' roof
// photodiodes. Each group of one car's roof readings at one instant is handed to the
// FixedLightLocator with the car's own roof detector: a forward-model check of the whole chain
// (SUMO pose -> bridge optics -> readings -> locator) against SUMO's ground truth.
struct RoofReadings : BridgeSink {
  struct Instant {
    std::vector<FixedLightReading> noisy, noiseless;
  };
  // Keyed by (station, time in 0.1 ms): sample ticks (k x 0.01 s) and step ends (sums of 0.05 s)
  // meet within rounding, not bit for bit.
  using Key = std::pair<std::uint32_t, long long>;
  static Key key(std::uint32_t station, double t) { return {station, std::llround(t * 1e4)}; }
  std::map<Key, Instant> instants;
  std::map<Key, Eigen::Vector2d> truth;
  std::map<std::uint32_t, RoofDetector> roofs;
  void on_vehicle_appeared(const VehicleAppeared& e) override {
    if (e.config.roof) roofs[e.station_id] = *e.config.roof;
  }
  void on_photodiode_sample(const PhotodiodeSample& s) override {
    if (s.tx_station_id < kFirstInfrastructureStationId) return;
    auto& i = instants[key(s.rx_station_id, s.time_s)];
    i.noisy.push_back({s.tx_station_id, s.rss_w});
    i.noiseless.push_back({s.tx_station_id, s.noiseless_w});
  }
  void on_ground_truth(const GroundTruth& g) override { truth[key(g.station_id, g.time_s)] = g.pose.position; }
};

TEST(Scenarios, TunnelLightsLocateEveryCarUnderThemFromItsRoofPhotodiode) {
  const io::LightMap map = io::read_light_map_file(std::string(V2VLP_SCENARIOS_DIR) + "/tunnel/tunnel.lights.json");
  ASSERT_GT(map.lights.size(), 100u);
  LibsumoOptions o;
  o.sumocfg = std::string(V2VLP_SCENARIOS_DIR) + "/tunnel/tunnel.sumocfg";
  auto sumo = make_libsumo_simulation(o);
  BridgeConfig config;
  config.fixed_lights = map.lights;
  Bridge bridge(*sumo, config);
  RoofReadings r;
  bridge.add_sink(r);
  bridge.run_until(1000.0, /*stop_when_empty=*/false);
  EXPECT_GE(r.roofs.size(), kMinVehicles);
  EXPECT_GT(bridge.counters().optics.fixed_light_links, 0u);

  // Readings at step ends, where SUMO's pose is the truth (between steps the bridge interpolates).
  // The tube is x 100..700 m; 10 m in from its ends a roof sees lights of both rows (layout:
  // tunnel.lights.json), so every such instant must give a fix.
  constexpr double kInsideFromM = 110.0, kInsideToM = 690.0;
  // Noiseless readings give the truth to the locator's own convergence (LM tolerances 1e-10,
  // relative, on positions of some 100 m): 1e-6 m leaves a wide margin.
  constexpr double kNoiselessToleranceM = 1e-6;
  std::size_t inside = 0, fixed = 0;
  double chi2_sum = 0.0, max_noisy_error = 0.0;
  for (const auto& [key, where] : r.truth) {
    if (where.x() < kInsideFromM || where.x() > kInsideToM || !r.roofs.count(key.first)) continue;
    ++inside;
    const auto it = r.instants.find(key);
    if (it == r.instants.end()) continue;  // no light decoded: counted by `fixed` below
    const RoofDetector& roof = r.roofs.at(key.first);
    const FixedLightLocator locator(map.lights, roof.detector, roof.height_m, Optics(config.optics).noise_params());
    const auto clean = locator.locate(it->second.noiseless);
    if (clean.status != FixedLightLocator::Status::ok) continue;
    ++fixed;
    EXPECT_LT((clean.position - where).norm(), kNoiselessToleranceM) << "station " << key.first << " at " << 1e-4 * key.second;
    const auto noisy = locator.locate(it->second.noisy);
    ASSERT_EQ(noisy.status, FixedLightLocator::Status::ok) << noisy.message;
    const Eigen::Vector2d e = noisy.position - where;
    chi2_sum += e.dot(noisy.covariance.inverse() * e);
    max_noisy_error = std::max(max_noisy_error, e.norm());
  }
  ASSERT_GT(inside, 1000u) << "car instants inside the tube";
  EXPECT_EQ(fixed, inside) << "every instant under the lights gives a fix";
  // The reported covariance is honest: e^T C^-1 e is chi-square with 2 degrees of freedom, mean 2;
  // over > 1000 independent fixes its mean has a standard deviation of 2/sqrt(1000) = 0.063, so
  // [1.7, 2.3] is about five of them (the nonlinearity at these SNRs is far smaller).
  const double mean_chi2 = chi2_sum / static_cast<double>(fixed);
  EXPECT_GT(mean_chi2, 1.7);
  EXPECT_LT(mean_chi2, 2.3);
  std::printf("tunnel: %zu car instants inside, mean chi2 %.3f, worst error %.3f m\n", inside, mean_chi2, max_noisy_error);
}

}  // namespace
}  // namespace v2vlp::sim_bridge
