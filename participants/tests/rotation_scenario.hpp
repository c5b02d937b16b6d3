#pragma once
// Test scenario from the forward model, as in seed 000's experiments: stationary vehicles that
// rotate in place. Each vehicle carries one LED and one photodiode at the same front mount and
// turns about that mount point (so the LED -> photodiode vector is unchanged by a rotation, which
// is what the two-sample methods need), so its centre moves on a circle: the beacons report that
// displacement and the localizer must undo the mount offsets.
//
// Shared by the participants unit tests and the multi-process DDS tests (tests/dds/).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/participants/frame_matcher.hpp"

namespace v2vlp::test {

struct Turn {
  double start_s, end_s, rate_rad_s;  // yaw rate (CCW positive) over [start, end]
};

struct RotatingVehicle {
  VehicleConfig config;
  Eigen::Vector2d pivot_world = Eigen::Vector2d::Zero();  // world position of the pivot (fixed)
  double yaw0 = 0.0;
  std::vector<Turn> turns;
  // The body point the vehicle turns about; empty: the sensors' front mount (the seed's rig).
  std::optional<Eigen::Vector2d> pivot_body;

  double yaw(double t) const {
    double y = yaw0;
    for (const auto& turn : turns) y += turn.rate_rad_s * std::clamp(t - turn.start_s, 0.0, turn.end_s - turn.start_s);
    return wrap_pi(y);
  }
  const Eigen::Vector2d& mount() const { return config.emitters.front().mount; }
  Pose2 pose(double t) const {
    const double y = yaw(t);
    const Pose2 rotation_only{Eigen::Vector2d::Zero(), y};
    return Pose2{pivot_world - rotation_only.to_world(pivot_body.value_or(mount())), y};
  }
};

// A vehicle whose LED and photodiode both sit at the front centre and look forward.
inline VehicleConfig front_sensor_vehicle(std::uint32_t station_id, double fov_rad = deg_to_rad(60.0)) {
  VehicleConfig v;
  v.station_id = station_id;
  v.length_m = 4.5;
  v.width_m = 1.8;
  MountedEmitter e;
  e.led_id = 0;
  e.emitter.power_w = 2.0;
  e.emitter.lambertian_order = 1.0;
  e.mount = {2.25, 0.0};
  e.boresight_rad = 0.0;
  v.emitters.push_back(e);
  MountedDetector d;
  d.detector_id = 0;
  d.detector.area_m2 = 1e-4;
  d.detector.gain = 1.0;
  d.detector.noise_w = 0.0;
  d.detector.fov_rad = fov_rad;
  d.mount = {2.25, 0.0};
  d.boresight_rad = 0.0;
  v.detectors.push_back(d);
  return v;
}

struct Scenario {
  std::vector<RotatingVehicle> vehicles;
  double duration_s = 12.0;
  double beacon_period_s = 0.1;   // 10 Hz, the highest CAM rate
  double sample_period_s = 0.02;  // 50 Hz photodiode readings

  const RotatingVehicle* find(std::uint32_t id) const {
    for (const auto& v : vehicles)
      if (v.config.station_id == id) return &v;
    return nullptr;
  }

  // Beacons of every vehicle, in time order.
  std::vector<participants::BeaconData> beacons() const {
    std::vector<participants::BeaconData> out;
    const int n = static_cast<int>(std::floor(duration_s / beacon_period_s + 1e-9));
    for (int k = 0; k <= n; ++k) {
      const double t = k * beacon_period_s;
      for (const auto& v : vehicles) {
        const Pose2 now = v.pose(t);
        Eigen::Vector2d disp = Eigen::Vector2d::Zero();
        double disp_std = -1.0;
        if (k > 0) {
          const Pose2 prev = v.pose((k - 1) * beacon_period_s);
          disp = prev.to_body(now.position);  // centre's displacement in the previous body frame
          disp_std = 0.0;
        }
        out.push_back(participants::make_beacon(v.config, t, yaw_to_heading_deg(now.yaw), disp, disp_std));
      }
    }
    return out;
  }

  // Noiseless readings of every (LED, photodiode) pair of different vehicles that light reaches.
  std::vector<participants::PhotodiodeData> samples() const {
    std::vector<participants::PhotodiodeData> out;
    const int n = static_cast<int>(std::floor(duration_s / sample_period_s + 1e-9));
    for (int j = 0; j <= n; ++j) {
      const double t = j * sample_period_s;
      for (const auto& rx : vehicles) {
        for (const auto& tx : vehicles) {
          if (&rx == &tx) continue;
          const Pose2 rp = rx.pose(t), tp = tx.pose(t);
          for (const auto& d : rx.config.detectors) {
            for (const auto& e : tx.config.emitters) {
              const Channel channel(e.emitter, d.detector);
              const auto p = channel.received_power(tp.to_world(e.mount), tp.yaw + e.boresight_rad,
                                                    rp.to_world(d.mount), rp.yaw + d.boresight_rad);
              if (!p || !(*p > 0.0)) continue;
              out.push_back({rx.config.station_id, d.detector_id, tx.config.station_id, e.led_id, t, *p});
            }
          }
        }
      }
    }
    return out;
  }

  // The neighbour's centre in the ego body frame and the relative yaw at time t.
  struct Truth {
    Eigen::Vector2d position_body;
    double relative_yaw;
  };
  Truth truth(std::uint32_t ego, std::uint32_t neighbour, double t) const {
    const Pose2 e = find(ego)->pose(t), n = find(neighbour)->pose(t);
    return {e.to_body(n.position), angle_diff(e.yaw, n.yaw)};
  }
};

// Two vehicles face each other, `gap_m` between their fronts, on a north-south line. A's heading
// starts at 350 deg, so its turns cross north (359 -> 1 deg). Phases: A turns (B still), B turns
// (A still), A turns back, B turns back, both turn.
inline Scenario facing_pair(double gap_m = 8.0) {
  Scenario s;
  RotatingVehicle a, b;
  a.config = front_sensor_vehicle(1);
  b.config = front_sensor_vehicle(2);
  a.pivot_world = {0.0, 0.0};
  b.pivot_world = {0.0, gap_m};
  a.yaw0 = heading_deg_to_yaw(350.0);
  b.yaw0 = heading_deg_to_yaw(180.0);
  const double r = deg_to_rad(10.0), rb = deg_to_rad(8.0);
  a.turns = {{0.5, 2.5, -r}, {5.5, 7.5, r}, {10.5, 11.5, -r}};  // 350 -> 10 (through north), back, 350 -> 0
  b.turns = {{3.0, 5.0, rb}, {8.0, 10.0, -rb}, {10.5, 11.5, rb}};
  s.vehicles = {a, b};
  s.duration_s = 12.0;
  return s;
}

// Fleet file and replay log (beacons.csv, photodiode.csv) of a scenario, as `v2vlp vehicle` reads them.
inline void write_fleet_json(const Scenario& s, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "{\"vehicles\":[";
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const auto& v = s.vehicles[i].config;
    out << (i ? "," : "") << "{\"station_id\":" << v.station_id << ",\"length_m\":" << v.length_m
        << ",\"width_m\":" << v.width_m << ",\"emitters\":[";
    for (std::size_t k = 0; k < v.emitters.size(); ++k) {
      const auto& e = v.emitters[k];
      out << (k ? "," : "") << "{\"led_id\":" << e.led_id << ",\"power_w\":" << e.emitter.power_w
          << ",\"lambertian_order\":" << e.emitter.lambertian_order << ",\"x_m\":" << e.mount.x()
          << ",\"y_m\":" << e.mount.y() << ",\"boresight_deg\":" << wrap_360(-rad_to_deg(e.boresight_rad)) << "}";
    }
    out << "],\"detectors\":[";
    for (std::size_t k = 0; k < v.detectors.size(); ++k) {
      const auto& d = v.detectors[k];
      out << (k ? "," : "") << "{\"detector_id\":" << d.detector_id << ",\"area_m2\":" << d.detector.area_m2
          << ",\"gain\":" << d.detector.gain << ",\"noise_w\":" << d.detector.noise_w
          << ",\"fov_deg\":" << rad_to_deg(d.detector.fov_rad) << ",\"x_m\":" << d.mount.x() << ",\"y_m\":" << d.mount.y()
          << ",\"boresight_deg\":" << wrap_360(-rad_to_deg(d.boresight_rad)) << "}";
    }
    out << "]}";
  }
  out << "]}\n";
}

inline void write_replay_log(const Scenario& s, const std::string& dir) {
  std::ofstream b(dir + "/beacons.csv");
  b.precision(17);
  b << "time_s,station_id,heading_deg,disp_forward_m,disp_left_m\n";
  for (const auto& x : s.beacons())
    b << x.time_s << ',' << x.station_id << ',' << x.heading_deg << ',' << x.displacement_m.x() << ','
      << x.displacement_m.y() << '\n';
  std::ofstream p(dir + "/photodiode.csv");
  p.precision(17);
  p << "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w\n";
  for (const auto& x : s.samples())
    p << x.time_s << ',' << x.rx_station_id << ',' << x.detector_id << ',' << x.tx_station_id << ',' << x.led_id << ','
      << x.rss_w << '\n';
}

}  // namespace v2vlp::test
