#pragma once
// The one boundary between SUMO's vehicle geometry and v2vlp's: SUMO reports the centre of
// the front bumper and an angle in degrees clockwise from north; v2vlp works with the
// vehicle centre and a yaw in radians counter-clockwise from east (DESIGN.md).

#include <Eigen/Core>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::sim_bridge {

// Vehicle-centre pose from SUMO's front-bumper position [m], angle [deg CW from north] and
// vehicle length [m]: the centre lies length/2 behind the bumper along the heading.
// Throws std::invalid_argument (naming the field) on a non-finite input or a length <= 0.
Pose2 sumo_to_centre_pose(const Eigen::Vector2d& front_bumper, double sumo_angle_deg, double length_m);

// The inverse: SUMO's front-bumper position of a vehicle-centre pose.
Eigen::Vector2d centre_to_front_bumper(const Pose2& centre, double length_m);

}  // namespace v2vlp::sim_bridge
