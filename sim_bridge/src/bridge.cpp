#include "v2vlp/sim_bridge/bridge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/sim_bridge/sumo_pose.hpp"

namespace v2vlp::sim_bridge {

const char* to_string(DisappearReason reason) {
  return reason == DisappearReason::arrived ? "arrived" : "vanished";
}

void BridgeConfig::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(field) + " must be finite and > 0, got " + std::to_string(v));
  };
  auto non_negative = [](double v, const char* field) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(field) + " must be finite and >= 0, got " + std::to_string(v));
  };
  positive(beacon_period_s, "beacon_period_s");
  positive(sample_period_s, "sample_period_s");
  non_negative(compass_white_sigma_deg, "compass_white_sigma_deg");
  non_negative(compass_bias_sigma_deg, "compass_bias_sigma_deg");
  non_negative(odometry_speed_sigma_mps, "odometry_speed_sigma_mps");
  non_negative(odometry_accel_density, "odometry_accel_density");
  gnss.validate();
  if (first_station_id == 0) throw std::invalid_argument("first_station_id must be >= 1 (0 is reserved)");
  if (first_station_id >= kFirstInfrastructureStationId)
    throw std::invalid_argument("first_station_id must be below the infrastructure ids (" +
                                std::to_string(kFirstInfrastructureStationId) + ")");
  std::set<std::uint32_t> light_ids;
  for (const FixedLight& l : fixed_lights) {
    const std::string which = "fixed_lights: light " + std::to_string(l.light_id);
    if (l.light_id < kFirstInfrastructureStationId)
      throw std::invalid_argument(which + ": id must be >= " + std::to_string(kFirstInfrastructureStationId));
    if (!light_ids.insert(l.light_id).second) throw std::invalid_argument(which + ": duplicate id");
    if (!l.position.allFinite() || !(l.position.z() > 0.0))
      throw std::invalid_argument(which + ": position must be finite and above the road");
    l.emitter.validate();
  }
  optics.validate();
}

namespace {

// Event times are tick indices times the period, so that they never drift, and a tick
// belongs to the step whose interval (t_prev, t] holds it, within this slack.
constexpr double kTickSlackS = 1e-9;

struct VehicleState {
  std::uint32_t station_id = 0;
  VehicleDescription description;
  VehicleConfig config;
  Rng rng;
  CompassNoise compass;
  Rng gnss_rng;  // a stream of its own: the other sensors' draws do not depend on GNSS
  GaussMarkovGnss gnss;
  bool has_fix = false;
  double fix_time = 0.0;
  bool present = false;    // on the network after the current step
  bool has_prev = false;   // also at the previous step, with continuous motion in between
  Pose2 prev_pose, pose;
  double prev_speed = 0.0, speed = 0.0;
  bool teleporting = false;
  bool has_beacon = false;  // the displacement baseline
  Pose2 beacon_pose;
  double beacon_time = 0.0;
  double beacon_heading_deg = 0.0;  // as reported in the previous beacon
  Eigen::Vector2d odometer = Eigen::Vector2d::Zero();
  double odometer_variance = 0.0;
  std::uint32_t odometer_epoch = 0;
  // Its beacons at next_beacon_tick * period + beacon_phase_s (BridgeConfig::unaligned_beacon_clocks).
  double beacon_phase_s = 0.0;
  std::uint64_t next_beacon_tick = 0;

  VehicleState(Rng r, const CompassNoise& c, Rng g, const GnssNoiseParams& gp)
      : rng(std::move(r)), compass(c), gnss_rng(std::move(g)), gnss(gp, gnss_rng) {}
};

// One stream per (seed, station, sensor); the salt tells the streams apart.
constexpr std::uint32_t kSensorsSalt = 0x76326c70u;  // compass, odometry, photodiodes
constexpr std::uint32_t kGnssSalt = 0x676e7373u;     // GNSS
constexpr std::uint32_t kClockSalt = 0x636c6f63u;    // the beacon clock's phase

Rng vehicle_rng(std::uint64_t seed, std::uint32_t station_id, std::uint32_t salt) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), station_id, salt};
  return Rng(seq);
}

std::uint64_t first_tick_after(double t, double period) {
  const double k = std::floor((t + kTickSlackS) / period) + 1.0;
  return k < 0.0 ? 0 : static_cast<std::uint64_t>(k);
}

}  // namespace

struct Bridge::Impl {
  TrafficSimulation& traffic;
  const BridgeConfig& config;
  std::vector<BridgeSink*> sinks;
  Optics optics;
  OdometryNoise odometry;
  std::map<std::string, std::uint32_t> station_ids;
  std::map<std::string, VehicleState> vehicles;  // on the network or teleporting
  std::uint32_t next_station_id;
  std::uint64_t next_sample_tick = 0;
  BridgeCounters counters;

  Impl(TrafficSimulation& t, const BridgeConfig& c)
      : traffic(t), config(c), optics(c.optics),
        odometry(c.odometry_speed_sigma_mps, c.odometry_accel_density), next_station_id(c.first_station_id) {
    const double t0 = traffic.time_s();
    next_sample_tick = first_tick_after(t0, config.sample_period_s);
  }

  template <class F>
  void emit(F&& f) {
    for (BridgeSink* s : sinks) f(*s);
  }

  // time: when it appears; after: the start of that step (its first beacon is the first of its
  // ticks after that, as the sample ticks are).
  VehicleState& appear(const std::string& id, const VehicleDescription& d, double time, double after) {
    const std::uint32_t station = next_station_id++;
    station_ids[id] = station;
    Rng rng = vehicle_rng(config.seed, station, kSensorsSalt);
    const CompassNoise compass(deg_to_rad(config.compass_bias_sigma_deg), deg_to_rad(config.compass_white_sigma_deg), rng);
    VehicleState& v = vehicles.emplace(id, VehicleState(std::move(rng), compass, vehicle_rng(config.seed, station, kGnssSalt),
                                                        config.gnss)).first->second;
    v.station_id = station;
    if (config.unaligned_beacon_clocks) {
      Rng clock = vehicle_rng(config.seed, station, kClockSalt);
      v.beacon_phase_s = std::uniform_real_distribution<double>(0.0, config.beacon_period_s)(clock);
    }
    v.next_beacon_tick = first_tick_after(after - v.beacon_phase_s, config.beacon_period_s);
    v.description = d;
    v.config = config.vehicle_config ? config.vehicle_config(d, station) : default_vehicle_config(config.fleet, d, station);
    v.config.station_id = station;
    ++counters.appeared;
    const VehicleAppeared e{time, station, v.description, v.config};
    emit([&](BridgeSink& s) { s.on_vehicle_appeared(e); });
    return v;
  }

  // Pose and speed at time s in (t_prev, t], or false when the vehicle was not there.
  static bool state_at(const VehicleState& v, double s, double t_prev, double t, Pose2& pose, double& speed,
                       double& yaw_rate) {
    if (!v.present) return false;
    const double dt = t - t_prev;
    if (!v.has_prev || dt <= 0.0) {
      if (std::abs(s - t) > kTickSlackS) return false;  // it exists only from t on
      pose = v.pose;
      speed = v.speed;
      yaw_rate = 0.0;
      return true;
    }
    const double a = std::clamp((s - t_prev) / dt, 0.0, 1.0);
    pose.position = (1.0 - a) * v.prev_pose.position + a * v.pose.position;
    const double turn = angle_diff(v.prev_pose.yaw, v.pose.yaw);
    pose.yaw = wrap_pi(v.prev_pose.yaw + a * turn);
    speed = (1.0 - a) * v.prev_speed + a * v.speed;
    yaw_rate = turn / dt;
    return true;
  }

  static double next_beacon_time(const VehicleState& v, double period) {
    return static_cast<double>(v.next_beacon_tick) * period + v.beacon_phase_s;
  }

  // The beacons of every vehicle whose clock ticks at s (all of them with aligned clocks).
  void beacons_at(double s, double t_prev, double t) {
    const double white = deg_to_rad(config.compass_white_sigma_deg), bias = deg_to_rad(config.compass_bias_sigma_deg);
    for (auto& [id, v] : vehicles) {
      if (next_beacon_time(v, config.beacon_period_s) > s + kTickSlackS) continue;
      ++v.next_beacon_tick;
      Pose2 pose;
      double speed = 0.0, yaw_rate = 0.0;
      if (v.teleporting || !state_at(v, s, t_prev, t, pose, speed, yaw_rate)) continue;
      Beacon b;
      b.time_s = s;
      b.station_id = v.station_id;
      b.heading_deg = yaw_to_heading_deg(v.compass.measure(pose.yaw, v.rng));
      b.heading_sigma_deg = rad_to_deg(std::hypot(white, bias));
      b.speed_mps = speed;
      b.yaw_rate_rad_s = yaw_rate;
      b.length_m = v.config.length_m;
      b.width_m = v.config.width_m;
      if (v.has_beacon) {
        const double dt = s - v.beacon_time;
        const Eigen::Vector2d truth = v.beacon_pose.to_body(pose.position);
        const Eigen::Vector2d measured = odometry.measure(truth, dt, v.rng);
        b.displacement_valid = true;
        b.disp_forward_m = measured.x();
        b.disp_left_m = measured.y();
        b.disp_sigma_m = odometry.odometry_sigma_m(dt);
        v.odometer += Pose2{Eigen::Vector2d::Zero(), heading_deg_to_yaw(v.beacon_heading_deg)}.to_world(measured);
        v.odometer_variance += b.disp_sigma_m * b.disp_sigma_m;
      } else {
        // No displacement into this beacon: a new odometer epoch starts here.
        ++v.odometer_epoch;
        v.odometer.setZero();
        v.odometer_variance = 0.0;
      }
      b.odometer_m = v.odometer;
      b.odometer_variance_m2 = v.odometer_variance;
      b.odometer_epoch = v.odometer_epoch;
      v.beacon_heading_deg = b.heading_deg;
      v.has_beacon = true;
      v.beacon_pose = pose;
      v.beacon_time = s;
      ++counters.beacons;
      emit([&](BridgeSink& sink) { sink.on_beacon(b); });

      // The GNSS error evolves over the time since the previous fix (also across a teleport:
      // it belongs to the receiver, not to the motion).
      const Eigen::Vector2d p = v.gnss.fix(pose.position, v.has_fix ? s - v.fix_time : 0.0, v.gnss_rng);
      v.has_fix = true;
      v.fix_time = s;
      const GnssFix fix{s, v.station_id, p.x(), p.y(), config.gnss.sigma_m};
      ++counters.gnss_fixes;
      emit([&](BridgeSink& sink) { sink.on_gnss_fix(fix); });
    }
  }

  void samples_at(double s, double t_prev, double t) {
    std::vector<PlacedVehicle> placed;
    std::map<std::uint32_t, VehicleState*> by_station;
    placed.reserve(vehicles.size());
    for (auto& [id, v] : vehicles) {
      PlacedVehicle p;
      double speed = 0.0, yaw_rate = 0.0;
      if (v.teleporting || !state_at(v, s, t_prev, t, p.pose, speed, yaw_rate)) continue;
      p.config = &v.config;
      placed.push_back(p);
      by_station[v.station_id] = &v;
    }
    std::vector<VisibleLink> links = optics.visible_links(placed);
    const std::vector<VisibleLink> overhead = optics.fixed_light_links(placed, config.fixed_lights);
    links.insert(links.end(), overhead.begin(), overhead.end());
    for (const VisibleLink& link : links) {
      VehicleState& rx = *by_station.at(link.rx_station_id);
      const MountedDetector* det = rx.config.find_detector(link.detector_id);
      const Detector& detector = det ? det->detector : rx.config.roof->detector;  // else a fixed light's link
      PhotodiodeSample sample;
      sample.time_s = s;
      sample.rx_station_id = link.rx_station_id;
      sample.detector_id = link.detector_id;
      sample.tx_station_id = link.tx_station_id;
      sample.led_id = link.led_id;
      sample.noiseless_w = link.power_w;
      sample.rss_w = optics.reading_w(link.power_w, detector.area_m2, rx.rng);
      ++counters.samples;
      emit([&](BridgeSink& sink) { sink.on_photodiode_sample(sample); });
    }
  }

  double step() {
    const double t_prev = traffic.time_s();
    const TrafficStep ts = traffic.step();
    const double t = ts.time_s;

    const std::set<std::string> started(ts.teleport_started.begin(), ts.teleport_started.end());
    const std::set<std::string> ended(ts.teleport_ended.begin(), ts.teleport_ended.end());
    const std::set<std::string> arrived(ts.arrived.begin(), ts.arrived.end());
    // Every question to SUMO before the first event of the step: when SUMO fails (a TraCI
    // server gone) the sinks hold whole steps, never part of one.
    std::map<std::string, VehicleDescription> described;
    for (const VehicleKinematics& k : ts.vehicles)
      if (vehicles.count(k.sumo_id) == 0) described.emplace(k.sumo_id, traffic.describe(k.sumo_id));
    ++counters.steps;  // whole steps only
    std::set<std::string> seen;
    for (const VehicleKinematics& k : ts.vehicles) {
      seen.insert(k.sumo_id);
      auto it = vehicles.find(k.sumo_id);
      VehicleState& v = it != vehicles.end() ? it->second : appear(k.sumo_id, described.at(k.sumo_id), t, t_prev);
      const Pose2 pose = sumo_to_centre_pose({k.front_x_m, k.front_y_m}, k.angle_deg, v.config.length_m);
      const bool continuous = v.present && !v.teleporting && ended.count(k.sumo_id) == 0;
      v.has_prev = continuous;
      v.prev_pose = v.pose;
      v.prev_speed = v.speed;
      v.pose = pose;
      v.speed = k.speed_mps;
      v.present = true;
      if (v.teleporting || ended.count(k.sumo_id) != 0) {
        v.teleporting = false;
        v.has_beacon = false;  // the jump is no motion: the next displacement is unavailable
      }
    }
    for (auto& [id, v] : vehicles) {
      if (seen.count(id) != 0) continue;
      v.present = false;
      v.has_prev = false;
      if (started.count(id) != 0) {
        ++counters.teleports;
        v.teleporting = true;
        v.has_beacon = false;
      }
    }

    // Beacons and samples in time order over (t_prev, t]; a beacon first when both fall together.
    for (;;) {
      double tb = std::numeric_limits<double>::infinity();
      for (const auto& [id, v] : vehicles) tb = std::min(tb, next_beacon_time(v, config.beacon_period_s));
      const double tp = static_cast<double>(next_sample_tick) * config.sample_period_s;
      const double next = std::min(tb, tp);
      if (next > t + kTickSlackS) break;
      if (tb <= tp + kTickSlackS && tb <= t + kTickSlackS) {
        beacons_at(tb, t_prev, t);
        continue;
      }
      samples_at(tp, t_prev, t);
      ++next_sample_tick;
    }

    for (const auto& [id, v] : vehicles) {
      if (!v.present) continue;
      GroundTruth g{t, v.station_id, v.pose, yaw_to_heading_deg(v.pose.yaw), v.speed};
      ++counters.truths;
      emit([&](BridgeSink& s) { s.on_ground_truth(g); });
    }

    for (auto it = vehicles.begin(); it != vehicles.end();) {
      const VehicleState& v = it->second;
      const bool gone = arrived.count(it->first) != 0;
      const bool vanished = !v.present && !v.teleporting;
      if (!gone && !vanished) { ++it; continue; }
      const VehicleDisappeared e{t, v.station_id, it->first, gone ? DisappearReason::arrived : DisappearReason::vanished};
      ++counters.disappeared;
      emit([&](BridgeSink& s) { s.on_vehicle_disappeared(e); });
      it = vehicles.erase(it);
    }
    counters.optics = optics.counters();
    emit([&](BridgeSink& s) { s.on_step_end(t); });
    return t;
  }
};

Bridge::Bridge(TrafficSimulation& traffic, const BridgeConfig& config) : config_(config) {
  config_.validate();
  if (!(traffic.step_length_s() > 0.0))
    throw std::invalid_argument("step length of the traffic simulation must be > 0, got " +
                                std::to_string(traffic.step_length_s()));
  impl_ = std::make_unique<Impl>(traffic, config_);
}

Bridge::~Bridge() = default;

void Bridge::add_sink(BridgeSink& sink) { impl_->sinks.push_back(&sink); }
double Bridge::step() { return impl_->step(); }

std::uint64_t Bridge::run_until(double until_s, bool stop_when_empty) {
  std::uint64_t n = 0;
  const double end = std::min(until_s, impl_->traffic.end_time_s());
  while (impl_->traffic.time_s() + 0.5 * impl_->traffic.step_length_s() < end) {
    if (stop_when_empty && n > 0 && impl_->traffic.min_expected_vehicles() == 0) break;
    step();
    ++n;
  }
  return n;
}

double Bridge::time_s() const { return impl_->traffic.time_s(); }
const BridgeCounters& Bridge::counters() const { return impl_->counters; }
const std::map<std::string, std::uint32_t>& Bridge::station_ids() const { return impl_->station_ids; }

std::optional<std::uint32_t> Bridge::station_id(const std::string& sumo_id) const {
  const auto it = impl_->station_ids.find(sumo_id);
  if (it == impl_->station_ids.end()) return std::nullopt;
  return it->second;
}

}  // namespace v2vlp::sim_bridge
