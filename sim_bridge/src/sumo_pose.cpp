#include "v2vlp/sim_bridge/sumo_pose.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {

Pose2 sumo_to_centre_pose(const Eigen::Vector2d& front_bumper, double sumo_angle_deg, double length_m) {
  if (!front_bumper.allFinite()) throw std::invalid_argument("sumo_to_centre_pose: front_bumper is not finite");
  if (!std::isfinite(sumo_angle_deg)) throw std::invalid_argument("sumo_to_centre_pose: sumo_angle_deg is not finite");
  if (!(length_m > 0.0) || !std::isfinite(length_m))
    throw std::invalid_argument("sumo_to_centre_pose: length_m must be finite and > 0, got " + std::to_string(length_m));
  Pose2 pose;
  pose.yaw = heading_deg_to_yaw(sumo_angle_deg);  // the one conversion of SUMO's angle
  pose.position = front_bumper - 0.5 * length_m * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
  return pose;
}

Eigen::Vector2d centre_to_front_bumper(const Pose2& centre, double length_m) {
  return centre.to_world(Eigen::Vector2d(0.5 * length_m, 0.0));
}

}  // namespace v2vlp::sim_bridge
