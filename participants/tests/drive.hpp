#pragma once
// Drives from the forward model (localization/tests/window_sim.hpp) as the localization service
// sees them: every vehicle's beacons (exact or with a compass and odometry noise) and every
// visible (neighbour LED, ego photodiode) reading (noiseless or with the receiver noise), in time
// order; and the service's pipeline without DDS: FrameMatcher, then (optionally) the
// MisbehaviourDetector, then the estimator. Shared by the estimator and misbehaviour tests.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "../../localization/tests/window_sim.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/misbehaviour.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"

namespace v2vlp::test {

using v2vlp::testing::Motion;
using v2vlp::testing::Scene;
using participants::BeaconData;
using participants::EstimatorStats;
using participants::FrameMatcher;
using participants::MatchedSample;
using participants::MisbehaviourDetector;
using participants::PhotodiodeData;
using participants::PoseEstimator;
using participants::RelativePoseEstimate;
using participants::WindowFitReport;
using participants::WindowPoseEstimator;
using participants::WindowPoseEstimatorOptions;

struct Stream {
  std::vector<RelativePoseEstimate> poses;
  EstimatorStats stats;
  std::vector<std::uint32_t> neighbours_at_end;
};

struct Vehicle {
  VehicleConfig config;
  Motion motion;
  double visible_until_s = 1e300;  // its light stops reaching the ego after this time
  // Its beacons at this offset plus whole beacon periods: its clock's phase against the
  // photodiode samples' (0: a beacon at every fifth sample of 100 Hz, as the bridge sends them).
  double beacon_offset_s = 0.0;
};

// What the sensors add to the model: all off by default (exact beacons, noiseless readings).
struct DriveNoise {
  const ShotThermalParams* receiver = nullptr;  // the photodiodes' noise
  double compass_white = 0.0, compass_bias_sigma = 0.0;  // each vehicle's compass [rad]
  double beacon_period_s = 0.05;
  const OdometryNoise* odometry = nullptr;
  double declared_disp_std_m = 0.0;  // what the beacons declare as displacement_std_m
  std::function<double(double t, std::uint32_t led_id, double rss)> distort;  // applied to every reading
};

// One beacon or one photodiode sample, at its time.
struct DriveEvent {
  double t;
  bool beacon;
  BeaconData b;
  PhotodiodeData p;
};

// The events of one ego and its neighbours over [0, duration]: beacons before the samples of the
// same time, as a vehicle sends them. rng may be null only when every noise is off.
inline std::vector<DriveEvent> drive_events(const Vehicle& ego, const std::vector<Vehicle>& neighbours,
                                            double duration_s, const DriveNoise& noise = {}, Rng* rng = nullptr) {
  std::vector<DriveEvent> events;
  auto add_beacons = [&](const Vehicle& v) {
    Scene s;
    s.t_ref = duration_s;
    s.window_s = duration_s - v.beacon_offset_s;
    s.beacon_period = noise.beacon_period_s;
    std::optional<CompassNoise> compass;
    if (rng && (noise.compass_white > 0.0 || noise.compass_bias_sigma > 0.0))
      compass.emplace(noise.compass_bias_sigma, noise.compass_white, *rng);
    const auto bs = s.beacons(v.motion, compass ? &*compass : nullptr, rng, noise.odometry);
    for (std::size_t k = 0; k < bs.size(); ++k)
      events.push_back({bs[k].time_s, true,
                        participants::make_beacon(v.config, bs[k].time_s, yaw_to_heading_deg(bs[k].yaw), bs[k].displacement,
                                    k == 0 ? -1.0 : noise.declared_disp_std_m),
                        {}});
  };
  add_beacons(ego);
  for (const auto& n : neighbours) {
    add_beacons(n);
    Scene s;
    s.ego = ego.config;
    s.neighbour = n.config;
    s.ego_motion = ego.motion;
    s.neighbour_motion = n.motion;
    s.t_ref = duration_s;
    s.window_s = duration_s;
    for (const auto& o : s.observations(noise.receiver, rng)) {
      if (o.time_s > n.visible_until_s || !(o.rss_w > 0.0)) continue;
      const double rss = noise.distort ? noise.distort(o.time_s, o.led_id, o.rss_w) : o.rss_w;
      events.push_back(
          {o.time_s, false, {}, {ego.config.station_id, o.detector_id, n.config.station_id, o.led_id, o.time_s, rss}});
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const DriveEvent& a, const DriveEvent& b) {
    if (a.t != b.t) return a.t < b.t;
    return a.beacon && !b.beacon;
  });
  return events;
}

// The service's pipeline over the events: the matcher, then (when given) the detector, which
// sees every accepted beacon before the samples it completes, keeps the samples of excluded
// neighbours from the estimator and removes the poses it withholds. Its window fits reach the
// detector through the estimator's on_fit (with_detector).
inline Stream feed(const VehicleConfig& ego, const std::vector<DriveEvent>& events, PoseEstimator& estimator,
                   MisbehaviourDetector* detector = nullptr) {
  FrameMatcher matcher(ego, {}, {});
  Stream r;
  auto pass = [&](const std::vector<MatchedSample>& matched) {
    for (const auto& m : matched) {
      if (detector && !detector->admit(m)) continue;
      auto poses = estimator.add(m);
      if (detector) poses = detector->filter(std::move(poses));
      for (auto& p : poses) r.poses.push_back(std::move(p));
    }
  };
  for (const auto& e : events) {
    if (!e.beacon) {
      pass(matcher.add_sample(e.p));
      continue;
    }
    const auto accepted = matcher.stats().beacons_accepted;
    auto matched = matcher.add_beacon(e.b);
    if (detector && matcher.stats().beacons_accepted > accepted) detector->add_beacon(e.b);
    pass(matched);
  }
  r.stats = estimator.stats();
  if (auto* w = dynamic_cast<WindowPoseEstimator*>(&estimator)) r.neighbours_at_end = w->neighbours();
  return r;
}

// Window options whose fits also go to `detector` (as the service wires them).
inline WindowPoseEstimatorOptions with_detector(WindowPoseEstimatorOptions o, MisbehaviourDetector& detector) {
  o.on_fit = [&detector, app = o.on_fit](const WindowFitReport& f) {
    detector.add_fit(f);
    if (app) app(f);
  };
  return o;
}

// The stream of one ego and its neighbours over [0, duration] through a FrameMatcher into
// `estimator`, in time order.
inline Stream run(const Vehicle& ego, const std::vector<Vehicle>& neighbours, double duration_s,
                  PoseEstimator& estimator, Rng* rng = nullptr, const ShotThermalParams* noise = nullptr,
                  double compass_white = 0.0, double compass_bias_sigma = 0.0, double beacon_period_s = 0.05,
                  const OdometryNoise* odometry = nullptr, double declared_disp_std_m = 0.0,
                  const std::function<double(double t, std::uint32_t led_id, double rss)>& distort = {}) {
  DriveNoise n;
  n.receiver = noise;
  n.compass_white = compass_white;
  n.compass_bias_sigma = compass_bias_sigma;
  n.beacon_period_s = beacon_period_s;
  n.odometry = odometry;
  n.declared_disp_std_m = declared_disp_std_m;
  n.distort = distort;
  return feed(ego.config, drive_events(ego, neighbours, duration_s, n, rng), estimator);
}

inline RelativeState truth(const Vehicle& ego, const Vehicle& neighbour, double t) {
  const Pose2 e = ego.motion.at(t), n = neighbour.motion.at(t);
  return {e.to_body(n.position), wrap_pi(n.yaw - e.yaw)};
}

// A follower (ego) behind a leader in traffic: random speeds, gaps, lateral offsets, headings
// anywhere (including across +-pi) and gentle constant yaw rates (both on the same bend).
inline std::pair<Vehicle, Vehicle> random_pair(Rng& rng, bool multiface) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vehicle ego, leader;
  ego.config = v2vlp::testing::car_with_front_receiver(1, multiface);
  leader.config = v2vlp::testing::car_with_tail_lights(2);
  ego.motion.yaw0 = -kPi + 2.0 * kPi * u(rng);
  ego.motion.speed = 5.0 + 10.0 * u(rng);
  ego.motion.yaw_rate = -0.1 + 0.2 * u(rng);
  const Pose2 start{Eigen::Vector2d::Zero(), ego.motion.yaw0};
  // Gap between the centres: 4.5 m of car plus 3..8 m nose to tail.
  leader.motion.p0 = start.to_world(Eigen::Vector2d(7.5 + 5.0 * u(rng), -1.0 + 2.0 * u(rng)));
  leader.motion.yaw0 = wrap_pi(ego.motion.yaw0 + deg_to_rad(-5.0 + 10.0 * u(rng)));
  leader.motion.speed = ego.motion.speed + (-0.7 + 1.4 * u(rng));
  leader.motion.yaw_rate = ego.motion.yaw_rate + (-0.02 + 0.04 * u(rng));
  return {ego, leader};
}

// A car in the next lane to the left, `ahead_m` of arc ahead of the ego on the ego's path: on
// the ego's bend, 3.5 m inside or outside it (the same centre of turn), with two tail lights.
inline Vehicle next_lane(const Vehicle& ego, std::uint32_t station_id, double ahead_m) {
  constexpr double kLane = 3.5;
  Vehicle other;
  other.config = v2vlp::testing::car_with_tail_lights(station_id);
  const Pose2 at = ego.motion.at(ahead_m / ego.motion.speed);
  other.motion.p0 = at.to_world(Eigen::Vector2d(0.0, kLane));
  other.motion.yaw0 = at.yaw;
  other.motion.yaw_rate = ego.motion.yaw_rate;
  other.motion.speed = ego.motion.speed - kLane * ego.motion.yaw_rate;
  return other;
}

}  // namespace v2vlp::test
