// The bridge's bookkeeping (lifecycle, beacons, sample timing, teleports) against a scripted
// traffic source whose motion is known in closed form. Real SUMO runs are in tests/sumo.
#include "v2vlp/sim_bridge/bridge.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/sim_bridge/sumo_pose.hpp"

namespace v2vlp::sim_bridge {
namespace {

constexpr double kStep = 0.05;
constexpr double kLength = 4.5;

// Vehicle centre poses as functions of time; the script reports them the way SUMO does
// (front bumper, degrees clockwise from north). A vehicle is on the network while its
// function returns a pose.
struct ScriptedTraffic final : TrafficSimulation {
  using Motion = std::function<std::optional<Pose2>(double t)>;
  std::map<std::string, Motion> motions;
  std::map<double, std::vector<std::string>> teleport_start, teleport_end, arrivals;  // by step time
  SumoVersion v{20, "scripted", 1, 15, 0};
  double t = 0.0;
  std::set<std::string> on_net;

  const SumoVersion& version() const override { return v; }
  double step_length_s() const override { return kStep; }
  double time_s() const override { return t; }
  int min_expected_vehicles() override { return 1; }
  double end_time_s() const override { return 1e9; }
  std::set<std::string> fail_describe;  // SUMO fails when asked about these (a server gone)
  VehicleDescription describe(const std::string& id) override {
    if (fail_describe.count(id) != 0) throw TrafficError("scripted: describe vehicle '" + id + "' failed", t);
    return {id, "car", "passenger", kLength, 1.8};
  }

  static std::vector<std::string> at(const std::map<double, std::vector<std::string>>& m, double t) {
    for (const auto& [time, ids] : m)
      if (std::abs(time - t) < 1e-9) return ids;
    return {};
  }
  TrafficStep step() override {
    t += kStep;
    TrafficStep s;
    s.time_s = t;
    s.teleport_started = at(teleport_start, t);
    s.teleport_ended = at(teleport_end, t);
    s.arrived = at(arrivals, t);
    std::set<std::string> now;
    for (const auto& [id, motion] : motions) {
      const auto pose = motion(t);
      if (!pose) continue;
      now.insert(id);
      const Eigen::Vector2d front = centre_to_front_bumper(*pose, kLength);
      s.vehicles.push_back({id, front.x(), front.y(), yaw_to_heading_deg(pose->yaw), 10.0});
    }
    for (const auto& id : now)
      if (!on_net.count(id)) s.departed.push_back(id);
    on_net = now;
    return s;
  }
};

struct Recorder : BridgeSink {
  std::vector<std::string> log;  // event kinds in order
  std::vector<VehicleAppeared> appeared;
  std::vector<VehicleDisappeared> disappeared;
  std::vector<Beacon> beacons;
  std::vector<PhotodiodeSample> samples;
  std::vector<GroundTruth> truth;
  std::vector<GnssFix> fixes;
  void on_gnss_fix(const GnssFix& f) override { fixes.push_back(f); }
  void on_vehicle_appeared(const VehicleAppeared& e) override { appeared.push_back(e); log.push_back("appeared"); }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override { disappeared.push_back(e); log.push_back("disappeared"); }
  std::vector<double> stream_times;  // beacons' and samples' times, in the order they came
  void on_beacon(const Beacon& b) override {
    beacons.push_back(b);
    stream_times.push_back(b.time_s);
  }
  void on_photodiode_sample(const PhotodiodeSample& s) override {
    samples.push_back(s);
    stream_times.push_back(s.time_s);
  }
  void on_ground_truth(const GroundTruth& g) override { truth.push_back(g); }
};

BridgeConfig noiseless() {
  BridgeConfig c;
  c.compass_white_sigma_deg = c.compass_bias_sigma_deg = 0.0;
  c.odometry_speed_sigma_mps = c.odometry_accel_density = 0.0;
  c.optics.noise = false;
  c.gnss.sigma_m = 0.0;
  return c;
}

ScriptedTraffic::Motion straight(double x0, double y0, double yaw, double speed, double from = 0.0, double until = 1e9) {
  return [=](double t) -> std::optional<Pose2> {
    if (t < from - 1e-9 || t > until + 1e-9) return std::nullopt;
    Pose2 p;
    p.yaw = yaw;
    p.position = Eigen::Vector2d(x0, y0) + speed * t * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    return p;
  };
}

// Rounding of the pose conversion and of the positions (~100 m): far below any noise model.
constexpr double kExactM = 1e-9;

TEST(Bridge, ReportsDisplacementsInThePreviousBeaconsBodyFrameOnACircle) {
  ScriptedTraffic traffic;
  const double r = 20.0, w = 0.5;  // 20 m radius, 0.5 rad/s: 10 m/s counter-clockwise
  traffic.motions["c"] = [=](double t) -> std::optional<Pose2> {
    Pose2 p;
    p.position = {r * std::cos(w * t), r * std::sin(w * t)};
    p.yaw = wrap_pi(w * t + kPi / 2);
    return p;
  };
  BridgeConfig cfg = noiseless();
  cfg.unaligned_beacon_clocks = false;  // a beacon on every step from t = 0: 400 in 20 s
  Bridge bridge(traffic, cfg);
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(20.0);  // more than a full turn: heading wraps through 0/360
  ASSERT_EQ(rec.beacons.size(), 400u);
  EXPECT_FALSE(rec.beacons[0].displacement_valid);
  // By hand: over dt the car turns by w dt along the chord; in the previous body frame the
  // displacement is (r sin(w dt), r (1 - cos(w dt))): forward and to the left.
  const double a = w * kStep;
  for (std::size_t i = 1; i < rec.beacons.size(); ++i) {
    const Beacon& b = rec.beacons[i];
    ASSERT_TRUE(b.displacement_valid);
    EXPECT_NEAR(b.disp_forward_m, r * std::sin(a), kExactM);
    EXPECT_NEAR(b.disp_left_m, r * (1.0 - std::cos(a)), kExactM);
    EXPECT_NEAR(b.yaw_rate_rad_s, w, 1e-9);
    const double true_heading = yaw_to_heading_deg(w * b.time_s + kPi / 2);
    EXPECT_NEAR(angle_diff(deg_to_rad(b.heading_deg), deg_to_rad(true_heading)), 0.0, 1e-9) << b.time_s;
  }
}

TEST(Bridge, NumbersStationsInOrderOfDepartureAndDisposesThemOnArrival) {
  ScriptedTraffic traffic;
  traffic.motions["b_late"] = straight(0.0, 0.0, 0.0, 10.0, 0.5, 1.0);
  traffic.motions["a_early"] = straight(0.0, 10.0, 0.0, 10.0, 0.0, 2.0);
  traffic.arrivals[1.05] = {"b_late"};
  Bridge bridge(traffic, noiseless());
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(1.5);
  ASSERT_EQ(rec.appeared.size(), 2u);
  EXPECT_EQ(rec.appeared[0].description.sumo_id, "a_early");
  EXPECT_EQ(rec.appeared[0].station_id, 1u);
  EXPECT_EQ(rec.appeared[1].description.sumo_id, "b_late");
  EXPECT_EQ(rec.appeared[1].station_id, 2u);
  EXPECT_NEAR(rec.appeared[1].time_s, 0.5, 1e-9);
  ASSERT_EQ(rec.disappeared.size(), 1u);
  EXPECT_EQ(rec.disappeared[0].station_id, 2u);
  EXPECT_EQ(rec.disappeared[0].reason, DisappearReason::arrived);
  EXPECT_NEAR(rec.disappeared[0].time_s, 1.05, 1e-9);
  for (const auto& b : rec.beacons)
    if (b.station_id == 2) {
      EXPECT_GE(b.time_s, 0.5 - 1e-9);
      EXPECT_LE(b.time_s, 1.0 + 1e-9);
    }
  EXPECT_EQ(bridge.station_id("b_late"), 2u);  // the mapping outlives the vehicle
  EXPECT_FALSE(bridge.station_id("nobody").has_value());
}

TEST(Bridge, DisposesAVehicleThatVanishesWithoutArriving) {
  ScriptedTraffic traffic;
  traffic.motions["gone"] = straight(0.0, 0.0, 0.0, 10.0, 0.0, 0.5);
  Bridge bridge(traffic, noiseless());
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(1.0);
  ASSERT_EQ(rec.disappeared.size(), 1u);
  EXPECT_EQ(rec.disappeared[0].reason, DisappearReason::vanished);
}

TEST(Bridge, SkipsATeleportingVehicleAndRestartsItsOdometryAfterwards) {
  ScriptedTraffic traffic;
  auto road = straight(0.0, 0.0, 0.0, 10.0);
  traffic.motions["t"] = [=](double t) -> std::optional<Pose2> {
    if (t > 1.0 + 1e-9 && t < 2.0 - 1e-9) return std::nullopt;  // off the network
    auto p = road(t);
    if (t >= 2.0 - 1e-9) p->position.x() += 500.0;  // reappears far ahead
    return p;
  };
  traffic.teleport_start[1.05] = {"t"};
  traffic.teleport_end[2.0] = {"t"};
  Bridge bridge(traffic, noiseless());
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(3.0);
  EXPECT_TRUE(rec.disappeared.empty());
  EXPECT_EQ(bridge.counters().teleports, 1u);
  bool first_after = true;
  for (const auto& b : rec.beacons) {
    EXPECT_FALSE(b.time_s > 1.0 + 1e-9 && b.time_s < 2.0 - 1e-9) << "beacon while teleporting at " << b.time_s;
    if (b.time_s >= 2.0 - 1e-9 && first_after) {
      EXPECT_FALSE(b.displacement_valid) << "the jump is not motion";
      first_after = false;
    } else if (b.time_s > 0.0 + 1e-9 && b.time_s != rec.beacons.front().time_s) {
      EXPECT_NEAR(b.disp_forward_m, 10.0 * kStep, kExactM) << b.time_s;
    }
  }
  for (const auto& g : rec.truth) EXPECT_FALSE(g.time_s > 1.0 + 1e-9 && g.time_s < 2.0 - 1e-9);
}

TEST(Bridge, SamplesAt100HzBetweenStepsWithPosesInterpolated) {
  ScriptedTraffic traffic;
  // A follower 10 m behind its leader (gap 5.5 m), both at 10 m/s: the geometry is constant,
  // so every interpolated sample must give the same power, equal to the channel model's.
  traffic.motions["leader"] = straight(10.0, 0.0, 0.0, 10.0);
  traffic.motions["follower"] = straight(0.0, 0.0, 0.0, 10.0);
  const BridgeConfig cfg = noiseless();
  Bridge bridge(traffic, cfg);
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(1.0);
  const VehicleConfig leader = default_vehicle_config(FleetKind::single, {"leader", "car", "passenger", kLength, 1.8}, 1);
  const VehicleConfig follower = default_vehicle_config(FleetKind::single, {"follower", "car", "passenger", kLength, 1.8}, 2);
  const double expected = *Channel(leader.find_emitter(0)->emitter, follower.find_detector(0)->detector)
                               .received_power(Eigen::Vector2d(10.0 - 2.25, -0.7), kPi, Eigen::Vector2d(2.25, 0.0), 0.0);
  std::map<std::uint32_t, int> tail_light_samples;
  double last_t = 0.0;
  for (const auto& s : rec.samples) {
    EXPECT_GE(s.time_s, last_t - 1e-12);
    last_t = s.time_s;
    EXPECT_NEAR(std::remainder(s.time_s, 0.01), 0.0, 1e-9);
    if (s.rx_station_id == bridge.station_id("follower") && s.detector_id == 0 && s.led_id <= 1) {
      EXPECT_NEAR(s.rss_w, expected, 1e-12 * expected) << s.time_s;
      ++tail_light_samples[s.led_id];
    }
  }
  // Both vehicles appear at 0.05 s: samples at 0.05, 0.06, ..., 1.00 (96 ticks) per tail light.
  EXPECT_EQ(tail_light_samples[0], 96);
  EXPECT_EQ(tail_light_samples[1], 96);
}

// Unsynchronised clocks: each vehicle beacons every period at a phase of its own (drawn per
// station from the seed: the same run repeats), between the photodiode samples, in time order
// with them; aligned clocks put every beacon on the samples' tick.
TEST(Bridge, UnalignedClocksGiveEachVehicleItsOwnBeaconPhase) {
  const auto run = [](bool unaligned, std::uint64_t seed) {
    ScriptedTraffic traffic;
    for (int i = 0; i < 6; ++i) traffic.motions["car" + std::to_string(i)] = straight(10.0 * i, 0.0, 0.0, 10.0);
    BridgeConfig cfg = noiseless();
    cfg.unaligned_beacon_clocks = unaligned;
    cfg.seed = seed;
    Bridge bridge(traffic, cfg);
    Recorder rec;
    bridge.add_sink(rec);
    bridge.run_until(2.0);
    return rec;
  };
  const auto phases = [](const Recorder& rec, double period) {
    std::map<std::uint32_t, std::vector<double>> times;
    for (const auto& b : rec.beacons) times[b.station_id].push_back(b.time_s);
    std::map<std::uint32_t, double> phase;
    for (const auto& [station, t] : times) {
      EXPECT_GE(t.size(), 38u) << station;  // 2 s at 20 Hz, from the first step on
      for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], period, 1e-9) << station;
      phase[station] = t.front() - period * std::floor(t.front() / period + 1e-9);
    }
    return phase;
  };
  const double period = BridgeConfig{}.beacon_period_s;
  const auto aligned = phases(run(false, 1), period);
  for (const auto& [station, ph] : aligned) EXPECT_NEAR(ph, 0.0, 1e-9) << station;

  const Recorder unaligned_run = run(true, 1);
  const auto unaligned = phases(unaligned_run, period);
  ASSERT_EQ(unaligned.size(), 6u);
  std::set<long> distinct;
  for (const auto& [station, ph] : unaligned) {
    EXPECT_GE(ph, 0.0);
    EXPECT_LT(ph, period);
    distinct.insert(std::lround(ph * 1e6));
  }
  EXPECT_EQ(distinct.size(), 6u) << "six clocks, six phases";
  EXPECT_EQ(phases(run(true, 1), period), unaligned) << "the phases repeat with the seed";
  EXPECT_NE(phases(run(true, 2), period), unaligned) << "and change with it";
  // Samples stay on their 100 Hz tick, beacons fall between them, and the stream keeps time order.
  for (const auto& smp : unaligned_run.samples) EXPECT_NEAR(std::remainder(smp.time_s, 0.01), 0.0, 1e-9);
  const auto off_tick = std::count_if(unaligned_run.beacons.begin(), unaligned_run.beacons.end(),
                                      [](const Beacon& b) { return std::abs(std::remainder(b.time_s, 0.01)) > 1e-6; });
  EXPECT_GT(off_tick, 0);
  ASSERT_FALSE(unaligned_run.stream_times.empty());
  for (std::size_t i = 1; i < unaligned_run.stream_times.size(); ++i)
    EXPECT_GE(unaligned_run.stream_times[i], unaligned_run.stream_times[i - 1]) << i;
}

TEST(Bridge, MakesOneGnssFixPerBeaconAtTheTruePositionWhenNoiseless) {
  ScriptedTraffic traffic;
  traffic.motions["a"] = straight(0.0, 0.0, 0.3, 10.0);
  traffic.motions["b"] = straight(20.0, 5.0, -1.0, 8.0);
  Bridge bridge(traffic, noiseless());
  Recorder rec;
  bridge.add_sink(rec);
  bridge.run_until(2.0);
  ASSERT_EQ(rec.fixes.size(), rec.beacons.size());
  EXPECT_EQ(bridge.counters().gnss_fixes, rec.fixes.size());
  for (std::size_t i = 0; i < rec.fixes.size(); ++i) {
    const GnssFix& f = rec.fixes[i];
    EXPECT_EQ(f.station_id, rec.beacons[i].station_id);
    EXPECT_DOUBLE_EQ(f.time_s, rec.beacons[i].time_s);
    const bool is_a = f.station_id == bridge.station_id("a");
    const Pose2 truth = *(is_a ? straight(0.0, 0.0, 0.3, 10.0) : straight(20.0, 5.0, -1.0, 8.0))(f.time_s);
    EXPECT_NEAR(f.east_m, truth.position.x(), kExactM) << f.time_s;
    EXPECT_NEAR(f.north_m, truth.position.y(), kExactM) << f.time_s;
    EXPECT_EQ(f.sigma_m, 0.0);
  }
}

TEST(Bridge, DrawsGnssFromAStreamOfItsOwnThatRepeatsWithTheSeed) {
  // The same traffic with and without GNSS noise: every other sensor's output is the same draw
  // for draw, and the GNSS errors repeat with the seed and differ between vehicles.
  const auto run = [](double gnss_sigma_m) {
    ScriptedTraffic traffic;
    traffic.motions["leader"] = straight(10.0, 0.0, 0.0, 10.0);
    traffic.motions["follower"] = straight(0.0, 0.0, 0.0, 10.0);
    BridgeConfig c;  // every noise model on
    c.gnss.sigma_m = gnss_sigma_m;
    Bridge bridge(traffic, c);
    Recorder rec;
    bridge.add_sink(rec);
    bridge.run_until(2.0);
    return rec;
  };
  const Recorder quiet = run(0.0), noisy = run(1.5), again = run(1.5);
  ASSERT_EQ(quiet.beacons.size(), noisy.beacons.size());
  for (std::size_t i = 0; i < quiet.beacons.size(); ++i) {
    EXPECT_EQ(quiet.beacons[i].heading_deg, noisy.beacons[i].heading_deg);
    EXPECT_EQ(quiet.beacons[i].disp_forward_m, noisy.beacons[i].disp_forward_m);
  }
  ASSERT_EQ(quiet.samples.size(), noisy.samples.size());
  ASSERT_FALSE(quiet.samples.empty());
  for (std::size_t i = 0; i < quiet.samples.size(); ++i) EXPECT_EQ(quiet.samples[i].rss_w, noisy.samples[i].rss_w);
  ASSERT_EQ(noisy.fixes.size(), again.fixes.size());
  ASSERT_EQ(noisy.fixes.size(), quiet.fixes.size());
  std::map<std::uint32_t, Eigen::Vector2d> first_error;
  for (std::size_t i = 0; i < noisy.fixes.size(); ++i) {
    EXPECT_EQ(noisy.fixes[i].east_m, again.fixes[i].east_m);
    EXPECT_EQ(noisy.fixes[i].north_m, again.fixes[i].north_m);
    const Eigen::Vector2d error(noisy.fixes[i].east_m - quiet.fixes[i].east_m, noisy.fixes[i].north_m - quiet.fixes[i].north_m);
    EXPECT_GT(error.norm(), 0.0);
    first_error.emplace(noisy.fixes[i].station_id, error);
  }
  ASSERT_EQ(first_error.size(), 2u);
  EXPECT_NE(first_error.begin()->second, first_error.rbegin()->second) << "each vehicle has its own receiver";
}

TEST(BridgeConfig, RejectsInvalidValuesNamingTheField) {
  ScriptedTraffic traffic;
  BridgeConfig c;
  c.beacon_period_s = 0.0;
  try {
    Bridge b(traffic, c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beacon_period_s"), std::string::npos) << e.what();
  }
  c = BridgeConfig{};
  c.compass_white_sigma_deg = NAN;
  EXPECT_THROW(Bridge(traffic, c), std::invalid_argument);
  c = BridgeConfig{};
  c.gnss.sigma_m = -1.0;
  try {
    Bridge b(traffic, c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gnss.sigma_m"), std::string::npos) << e.what();
  }
  c = BridgeConfig{};
  c.first_station_id = 0;
  EXPECT_THROW(Bridge(traffic, c), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp::sim_bridge

namespace v2vlp::sim_bridge {
namespace {

// SUMO failing inside a step (here: asked about the second of two new vehicles) leaves the sinks
// with every earlier step, whole, and nothing of the failing one: not the first vehicle's arrival,
// no beacon, sample or truth of that step.
TEST(Bridge, ASumoFailureInsideAStepEmitsNothingOfThatStep) {
  ScriptedTraffic traffic;
  traffic.motions["a"] = straight(0.0, 0.0, 0.0, 10.0);
  traffic.motions["b"] = straight(20.0, 0.0, 0.0, 10.0, 1.0);
  traffic.motions["c"] = straight(40.0, 0.0, 0.0, 10.0, 1.0);
  traffic.fail_describe = {"c"};
  Bridge bridge(traffic, noiseless());
  Recorder rec;
  bridge.add_sink(rec);
  double last = 0.0;
  try {
    for (;;) last = bridge.step();
  } catch (const TrafficError& e) {
    EXPECT_NE(std::string(e.what()).find("'c'"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(last, 1.0 - kStep, 1e-9) << "the step to 1.0 s, where b and c depart, failed";
  ASSERT_EQ(rec.appeared.size(), 1u);
  EXPECT_EQ(rec.appeared[0].description.sumo_id, "a");
  for (const Beacon& b : rec.beacons) EXPECT_LE(b.time_s, last + 1e-9);
  for (const PhotodiodeSample& x : rec.samples) EXPECT_LE(x.time_s, last + 1e-9);
  ASSERT_FALSE(rec.truth.empty());
  EXPECT_NEAR(rec.truth.back().time_s, last, 1e-9);
  EXPECT_EQ(bridge.counters().steps, static_cast<std::uint64_t>(std::llround(last / kStep)));
}

}  // namespace
}  // namespace v2vlp::sim_bridge
