#pragma once
// A vehicle's optical sensors as mounted on it, and 2D poses. Body frame: x forward, y left
// (ISO 8855), origin at the vehicle centre. Mount boresights are yaw offsets added to the
// vehicle yaw (tail light: pi, headlight and front photodiode: 0).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "v2vlp/localization/channel.hpp"

namespace v2vlp {

// A planar rigid pose: world position of the body origin and yaw (radians, CCW from east).
struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0.0;

  Eigen::Matrix2d rotation() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return (Eigen::Matrix2d() << c, -s, s, c).finished();
  }
  Eigen::Vector2d to_world(const Eigen::Vector2d& body_point) const { return position + rotation() * body_point; }
  Eigen::Vector2d to_body(const Eigen::Vector2d& world_point) const {
    return rotation().transpose() * (world_point - position);
  }
};

struct MountedEmitter {
  std::uint32_t led_id = 0;
  Emitter emitter;
  Eigen::Vector2d mount = Eigen::Vector2d::Zero();  // body frame [m]
  double boresight_rad = 0.0;                       // added to the vehicle yaw
};

struct MountedDetector {
  std::uint32_t detector_id = 0;
  Detector detector;
  Eigen::Vector2d mount = Eigen::Vector2d::Zero();
  double boresight_rad = 0.0;
};

// An upward-facing photodiode on the roof, at the vehicle centre, for fixed lights overhead
// (street, tunnel, garage lights: fixed_lights.hpp). Its field of view is about the vertical.
struct RoofDetector {
  std::uint32_t detector_id = 0;
  Detector detector;
  double height_m = 1.5;  // above the road surface [m]
};

struct VehicleConfig {
  std::uint32_t station_id = 0;
  double length_m = 4.5;
  double width_m = 1.8;
  std::vector<MountedEmitter> emitters;
  std::vector<MountedDetector> detectors;
  std::optional<RoofDetector> roof;  // none: the vehicle does not see fixed lights

  const MountedEmitter* find_emitter(std::uint32_t led_id) const {
    for (const auto& e : emitters) if (e.led_id == led_id) return &e;
    return nullptr;
  }
  const MountedDetector* find_detector(std::uint32_t detector_id) const {
    for (const auto& d : detectors) if (d.detector_id == detector_id) return &d;
    return nullptr;
  }
};

}  // namespace v2vlp
