// 10 s of the `highway` scenario through the bridge with real SUMO: embedded (libsumo), and
// through libtraci against a `sumo` server this test starts on a free port.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"
#include "v2vlp/sim_bridge/csv_sink.hpp"

extern char** environ;

namespace v2vlp::sim_bridge {
namespace {

const std::string kHighway = std::string(V2VLP_SCENARIOS_DIR) + "/highway/highway.sumocfg";
constexpr double kDurationS = 10.0;

// Everything the bridge emitted, by kind.
struct Recorder : BridgeSink {
  std::vector<VehicleAppeared> appeared;
  std::vector<VehicleDisappeared> disappeared;
  std::vector<Beacon> beacons;
  std::vector<PhotodiodeSample> samples;
  std::vector<GroundTruth> truth;
  void on_vehicle_appeared(const VehicleAppeared& e) override { appeared.push_back(e); }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override { disappeared.push_back(e); }
  void on_beacon(const Beacon& b) override { beacons.push_back(b); }
  void on_photodiode_sample(const PhotodiodeSample& s) override { samples.push_back(s); }
  void on_ground_truth(const GroundTruth& g) override { truth.push_back(g); }
};

// Checks that a run of the highway looks like the highway: straight eastward traffic at
// highway speeds, with beacons, samples and truth that agree with each other.
void expect_sane_highway_run(const Recorder& r, const BridgeConfig& cfg) {
  ASSERT_FALSE(r.appeared.empty());
  // 18 cars depart within the first 5 s (three platoons of six); SUMO may delay an insertion.
  EXPECT_GE(r.appeared.size(), 12u);
  EXPECT_LE(r.appeared.size(), 18u);
  std::set<std::uint32_t> ids;
  for (const auto& a : r.appeared) {
    EXPECT_TRUE(ids.insert(a.station_id).second) << "station id reused";
    EXPECT_EQ(a.config.station_id, a.station_id);
    EXPECT_EQ(a.description.vehicle_class, "passenger");
  }
  EXPECT_TRUE(r.disappeared.empty());  // nobody reaches the end of a 3 km road in 10 s

  // Beacons: 20 Hz per vehicle; heading = east (90 deg) within compass noise plus the
  // platoon's lane changes (a few degrees); displacement = speed x period within odometry
  // noise and acceleration over one period.
  std::map<std::uint32_t, std::vector<const Beacon*>> per_station;
  for (const auto& b : r.beacons) per_station[b.station_id].push_back(&b);
  EXPECT_EQ(per_station.size(), r.appeared.size());
  constexpr double kHeadingSlackDeg = 8.0;    // 0.5 deg bias + 0.5 deg white at 5 sigma, plus lane changes
  constexpr double kDispSlackM = 0.1;         // accel <= 4.5 m/s^2 over 50 ms: 6 mm, noise ~1 mm; lane changes
  for (const auto& [station, bs] : per_station) {
    ASSERT_FALSE(bs.empty());
    EXPECT_FALSE(bs.front()->displacement_valid) << "first beacon has no previous one";
    for (std::size_t i = 1; i < bs.size(); ++i) {
      const Beacon& b = *bs[i];
      EXPECT_NEAR(b.time_s - bs[i - 1]->time_s, cfg.beacon_period_s, 1e-9) << station;
      EXPECT_NEAR(angle_diff(deg_to_rad(b.heading_deg), deg_to_rad(90.0)), 0.0, deg_to_rad(kHeadingSlackDeg));
      EXPECT_GE(b.heading_deg, 0.0);
      EXPECT_LT(b.heading_deg, 360.0);
      ASSERT_TRUE(b.displacement_valid);
      EXPECT_NEAR(b.disp_forward_m, b.speed_mps * cfg.beacon_period_s, kDispSlackM) << station << " t=" << b.time_s;
      EXPECT_NEAR(b.disp_left_m, 0.0, kDispSlackM);
      EXPECT_GT(b.disp_sigma_m, 0.0);
      EXPECT_GE(b.speed_mps, 0.0);
      EXPECT_LT(b.speed_mps, 40.0);  // limit 33.3 m/s, speedDev 0.05
    }
  }
  // Expected beacon count: every vehicle from its departure to the end at 20 Hz.
  std::size_t expected_beacons = 0;
  for (const auto& a : r.appeared) expected_beacons += static_cast<std::size_t>(std::llround((kDurationS - a.time_s) / cfg.beacon_period_s)) + 1;
  EXPECT_NEAR(static_cast<double>(r.beacons.size()), static_cast<double>(expected_beacons), r.appeared.size());

  // Truth: on the road (y within the three 3.2 m lanes just south of y = 0), heading east.
  ASSERT_FALSE(r.truth.empty());
  for (const auto& g : r.truth) {
    EXPECT_GE(g.pose.position.x(), -5.0);
    EXPECT_LE(g.pose.position.x(), 3000.0);
    EXPECT_NEAR(g.pose.position.y(), -5.0, 5.0);
    EXPECT_NEAR(angle_diff(g.pose.yaw, 0.0), 0.0, deg_to_rad(6.0));
  }

  // Samples: the platoons follow each other within metres, so most cars see light; every
  // sample at a 10 ms tick, between two different known stations, of a positive power the
  // channel can give (1 W over >= 2 m: < 1e-5 W on 39.7 mm^2 with gain 2.5).
  ASSERT_FALSE(r.samples.empty());
  std::set<std::uint32_t> receivers;
  for (const auto& s : r.samples) {
    EXPECT_NE(s.rx_station_id, s.tx_station_id);
    EXPECT_TRUE(ids.count(s.rx_station_id) && ids.count(s.tx_station_id));
    EXPECT_NEAR(std::remainder(s.time_s, cfg.sample_period_s), 0.0, 1e-9);
    EXPECT_GT(s.noiseless_w, 0.0);
    EXPECT_LT(s.noiseless_w, 1e-5);
    EXPECT_TRUE(std::isfinite(s.rss_w));
    receivers.insert(s.rx_station_id);
  }
  EXPECT_GE(receivers.size(), r.appeared.size() / 2);
}

BridgeConfig test_config() {
  BridgeConfig cfg;
  cfg.seed = 42;
  return cfg;
}

TEST(BridgeOnHighway, RunsTenSecondsThroughEmbeddedSumoWithSaneBeaconsSamplesAndTruth) {
  LibsumoOptions o;
  o.sumocfg = kHighway;
  auto sumo = make_libsumo_simulation(o);
  EXPECT_GE(sumo->version().major * 100 + sumo->version().minor, kMinSumoMajor * 100 + kMinSumoMinor) << sumo->version().text;
  EXPECT_DOUBLE_EQ(sumo->step_length_s(), 0.05);
  const BridgeConfig cfg = test_config();
  Bridge bridge(*sumo, cfg);
  Recorder rec;
  bridge.add_sink(rec);
  const auto dir = std::filesystem::temp_directory_path() / ("v2vlp_sumo_highway_" + std::to_string(::getpid()));
  {
    CsvSink csv(dir.string());
    bridge.add_sink(csv);
    EXPECT_EQ(bridge.run_until(kDurationS), 200u);
    csv.finish();
  }
  EXPECT_NEAR(bridge.time_s(), kDurationS, 1e-9);
  const BridgeCounters& c = bridge.counters();
  std::printf("highway %g s: %zu vehicles, %zu beacons, %zu samples, %zu truths; links: %llu candidates, "
              "%llu out of range, %llu outside angles, %llu occluded, %llu visible\n",
              kDurationS, rec.appeared.size(), rec.beacons.size(), rec.samples.size(), rec.truth.size(),
              (unsigned long long)c.optics.candidate_links, (unsigned long long)c.optics.out_of_range,
              (unsigned long long)c.optics.outside_angles, (unsigned long long)c.optics.occluded,
              (unsigned long long)c.optics.visible);
  expect_sane_highway_run(rec, cfg);
  EXPECT_EQ(bridge.station_ids().size(), rec.appeared.size());
  // The CSV files hold one row per event (plus the header).
  auto rows = [&](const char* name) {
    std::ifstream in(dir / name);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n - 1;
  };
  EXPECT_EQ(rows("beacons.csv"), rec.beacons.size());
  EXPECT_EQ(rows("photodiode.csv"), rec.samples.size());
  EXPECT_EQ(rows("truth.csv"), rec.truth.size());
  EXPECT_EQ(rows("stations.csv"), rec.appeared.size());
  EXPECT_TRUE(std::filesystem::exists(dir / "fleet.json"));
  std::filesystem::remove_all(dir);
}

TEST(BridgeOnHighway, RejectsASecondEmbeddedSimulationAndAMissingScenario) {
  LibsumoOptions missing;
  missing.sumocfg = "no/such/scenario.sumocfg";
  EXPECT_THROW(make_libsumo_simulation(missing), std::runtime_error);
  LibsumoOptions o;
  o.sumocfg = kHighway;
  auto first = make_libsumo_simulation(o);
  EXPECT_THROW(make_libsumo_simulation(o), std::runtime_error);
}

int free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (fd >= 0) ::close(fd);
    return -1;
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

// A `sumo` server for the duration of a test; killed if still running at the end.
struct SumoServer {
  pid_t pid = -1;
  SumoServer(const std::string& cfg, int port) {
    // The server finds its XML schemas through SUMO_HOME (libsumo sets it for itself).
    if (V2VLP_SUMO_HOME[0] != '\0') ::setenv("SUMO_HOME", V2VLP_SUMO_HOME, /*overwrite=*/0);
    std::vector<std::string> args = {V2VLP_SUMO_BINARY, "-c", cfg, "--remote-port", std::to_string(port),
                                     "--step-length", "0.05", "--seed", "1", "--no-step-log", "true",
                                     "--num-clients", "1"};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid = -1;
  }
  ~SumoServer() {
    if (pid <= 0) return;
    int status = 0;
    for (int i = 0; i < 50; ++i) {  // it exits when its client closes; give it 5 s
      if (::waitpid(pid, &status, WNOHANG) == pid) return;
      ::usleep(100000);
    }
    ::kill(pid, SIGTERM);
    ::waitpid(pid, &status, 0);
  }
};

TEST(BridgeOnHighway, RunsTheSameTenSecondsThroughLibtraciAgainstASumoServer) {
  const int port = free_tcp_port();
  ASSERT_GT(port, 0);
  std::vector<GroundTruth> traci_truth;
  {
    SumoServer server(kHighway, port);
    ASSERT_GT(server.pid, 0) << "cannot start " << V2VLP_SUMO_BINARY;
    LibtraciOptions o;
    o.port = port;
    o.order = 1;
    auto sumo = make_libtraci_simulation(o);
    EXPECT_NEAR(sumo->step_length_s(), 0.05, 1e-12);
    const BridgeConfig cfg = test_config();
    Bridge bridge(*sumo, cfg);
    Recorder rec;
    bridge.add_sink(rec);
    bridge.run_until(kDurationS);
    expect_sane_highway_run(rec, cfg);
    traci_truth = rec.truth;
    sumo.reset();  // closes the connection: the server exits
  }
  // The same scenario and seed embedded gives the same traffic: the two access paths agree.
  LibsumoOptions o;
  o.sumocfg = kHighway;
  auto sumo = make_libsumo_simulation(o);
  Bridge bridge(*sumo, test_config());
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(kDurationS);
  ASSERT_EQ(rec.truth.size(), traci_truth.size());
  // TraCI sends positions as doubles: identical up to rounding of the pose conversion.
  for (std::size_t i = 0; i < rec.truth.size(); ++i) {
    EXPECT_EQ(rec.truth[i].station_id, traci_truth[i].station_id);
    EXPECT_NEAR((rec.truth[i].pose.position - traci_truth[i].pose.position).norm(), 0.0, 1e-9);
  }
}

TEST(ParseTraciAddress, SplitsHostAndPortAndRejectsMalformedOnes) {
  const LibtraciOptions o = parse_traci_address("localhost:8813");
  EXPECT_EQ(o.host, "localhost");
  EXPECT_EQ(o.port, 8813);
  EXPECT_EQ(parse_traci_address("::1:9000").host, "::1");
  for (const char* bad : {"localhost", ":8813", "host:", "host:0", "host:70000", "host:12x"})
    EXPECT_THROW(parse_traci_address(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace v2vlp::sim_bridge
