#pragma once
// Test scenes for the windowed estimator: two vehicles on constant-speed, constant-yaw-rate
// paths, their beacons and every visible (LED, photodiode) reading, straight from the model.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/trajectory.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/localization/window_estimator.hpp"

namespace v2vlp::testing {

// Unicycle motion: exact circular arcs (straight when the yaw rate is 0), standing from stop_s on.
struct Motion {
  Eigen::Vector2d p0 = Eigen::Vector2d::Zero();
  double yaw0 = 0.0, speed = 0.0, yaw_rate = 0.0;
  double stop_s = std::numeric_limits<double>::infinity();
  Pose2 at(double t) const {
    t = std::min(t, stop_s);
    Pose2 p;
    p.yaw = wrap_pi(yaw0 + yaw_rate * t);
    if (std::abs(yaw_rate) < 1e-12) {
      p.position = p0 + speed * t * Eigen::Vector2d(std::cos(yaw0), std::sin(yaw0));
    } else {
      const double y = yaw0 + yaw_rate * t, r = speed / yaw_rate;
      p.position = p0 + r * Eigen::Vector2d(std::sin(y) - std::sin(yaw0), std::cos(yaw0) - std::cos(y));
    }
    return p;
  }
};

inline Detector default_photodiode() {
  Detector d;
  d.area_m2 = 39.7e-6;
  d.fov_rad = deg_to_rad(70.0);
  d.gain = Detector::concentrator_gain(1.5, d.fov_rad);
  return d;
}

inline ShotThermalParams default_noise_night() {
  ShotThermalParams p = ShotThermalParams::night();
  p.responsivity_a_per_w = 0.5;
  p.bandwidth_hz = 10e6;
  p.averaged_symbols = 12;
  return p;
}

// Passenger car, 4.5 m x 1.8 m: two tail lights at the rear corners (1 W, 30 deg semi-angle).
inline VehicleConfig car_with_tail_lights(std::uint32_t id, bool brake_light = false) {
  VehicleConfig v;
  v.station_id = id;
  const double m = Emitter::lambertian_order_from_half_angle(deg_to_rad(30.0));
  v.emitters.push_back({0, Emitter{1.0, m}, Eigen::Vector2d(-2.25, 0.7), kPi});
  v.emitters.push_back({1, Emitter{1.0, m}, Eigen::Vector2d(-2.25, -0.7), kPi});
  if (brake_light) v.emitters.push_back({2, Emitter{0.5, m}, Eigen::Vector2d(-2.0, 0.0), kPi});
  return v;
}

// Receiver: one front photodiode, or three faces at -35, 0, +35 deg (seed 004's receiver).
inline VehicleConfig car_with_front_receiver(std::uint32_t id, bool multiface) {
  VehicleConfig v;
  v.station_id = id;
  if (multiface) {
    v.detectors.push_back({0, default_photodiode(), Eigen::Vector2d(2.25, 0.0), deg_to_rad(-35.0)});
    v.detectors.push_back({1, default_photodiode(), Eigen::Vector2d(2.25, 0.0), 0.0});
    v.detectors.push_back({2, default_photodiode(), Eigen::Vector2d(2.25, 0.0), deg_to_rad(35.0)});
  } else {
    v.detectors.push_back({0, default_photodiode(), Eigen::Vector2d(2.25, 0.0), 0.0});
  }
  return v;
}

struct Scene {
  VehicleConfig ego, neighbour;
  Motion ego_motion, neighbour_motion;
  double t_ref = 1.0, window_s = 1.0, beacon_period = 0.05, sample_period = 0.01;

  RelativeState truth() const {
    const Pose2 e = ego_motion.at(t_ref), n = neighbour_motion.at(t_ref);
    return {e.to_body(n.position), wrap_pi(n.yaw - e.yaw)};
  }
  // Noisy beacons with a compass and/or odometry noise model (either may be null; rng then must not be).
  std::vector<BeaconSample> beacons(const Motion& m, const CompassNoise* compass = nullptr, Rng* rng = nullptr,
                                    const OdometryNoise* odometry = nullptr) const {
    std::vector<BeaconSample> out;
    std::optional<Pose2> prev;
    const int n = static_cast<int>(std::lround(window_s / beacon_period));
    for (int i = 0; i <= n; ++i) {
      const double t = t_ref - window_s + i * beacon_period;
      const Pose2 p = m.at(t);
      BeaconSample b;
      b.time_s = t;
      b.yaw = compass ? compass->measure(p.yaw, *rng) : p.yaw;
      if (prev) {
        b.displacement = prev->to_body(p.position);
        if (odometry) b.displacement = odometry->measure(b.displacement, beacon_period, *rng);
      }
      prev = p;
      out.push_back(b);
    }
    return out;
  }
  // Every visible reading, noiseless or with the receiver noise.
  std::vector<RssObservation> observations(const ShotThermalParams* noise = nullptr, Rng* rng = nullptr,
                                           bool single_instant = false) const {
    std::vector<RssObservation> out;
    const int n = single_instant ? 0 : static_cast<int>(std::lround(window_s / sample_period));
    for (int i = 0; i <= n; ++i) {
      const double t = single_instant ? t_ref : t_ref - window_s + i * sample_period;
      const Pose2 e = ego_motion.at(t), nb = neighbour_motion.at(t);
      for (const auto& d : ego.detectors) {
        for (const auto& l : neighbour.emitters) {
          const Channel ch(l.emitter, d.detector);
          const auto p = ch.received_power(nb.to_world(l.mount), nb.yaw + l.boresight_rad, e.to_world(d.mount),
                                           e.yaw + d.boresight_rad);
          if (!p) continue;
          double z = *p;
          if (noise) z = ShotThermalNoise(*noise, d.detector.area_m2).sample(*p - ch.noise_w(), *rng) + ch.noise_w();
          out.push_back({t, d.detector_id, l.led_id, z});
        }
      }
    }
    return out;
  }
};

// Consecutive windows of one drive, sliding by step_samples sample periods: the beacons (one per
// sample instant, as a tracking service's pseudo-beacons) and the readings are drawn once, so
// that consecutive windows share their readings and their noise, as a tracker's do.
struct DriveWindow {
  double t_ref = 0.0;
  RelativeState truth;
  std::vector<BeaconSample> ego_beacons, nb_beacons;
  std::vector<RssObservation> observations;
};

inline std::vector<DriveWindow> sliding_windows(const Scene& first, int windows, int step_samples,
                                                const ShotThermalParams* noise, Rng* rng,
                                                const CompassNoise* compass = nullptr,
                                                const OdometryNoise* odometry = nullptr) {
  Scene all = first;
  const double slide = step_samples * first.sample_period;
  all.t_ref = first.t_ref + (windows - 1) * slide;
  all.window_s = first.window_s + (windows - 1) * slide;
  all.beacon_period = first.sample_period;
  const auto ego_b = all.beacons(all.ego_motion, compass, rng, odometry);
  const auto nb_b = all.beacons(all.neighbour_motion, compass, rng, odometry);
  const auto obs = all.observations(noise, rng);
  constexpr double kEps = 1e-9;  // sample times are sums of periods
  std::vector<DriveWindow> out;
  for (int w = 0; w < windows; ++w) {
    DriveWindow d;
    d.t_ref = first.t_ref + w * slide;
    Scene at = first;
    at.t_ref = d.t_ref;
    d.truth = at.truth();
    const double from = d.t_ref - first.window_s - kEps, to = d.t_ref + kEps;
    for (std::size_t i = 0; i < ego_b.size(); ++i) {
      if (ego_b[i].time_s < from || ego_b[i].time_s > to) continue;
      d.ego_beacons.push_back(ego_b[i]);
      d.nb_beacons.push_back(nb_b[i]);
    }
    for (const auto& o : obs)
      if (o.time_s >= from && o.time_s <= to) d.observations.push_back(o);
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace v2vlp::testing
