#pragma once
// Conversions between the generated DDS types (idl/v2vlp_types.idl) and the DDS-free structs,
// done once here: headings in degrees clockwise on the wire, yaws in radians CCW in the code.
// No validation: the receiving side (FrameMatcher) validates what arrives.

#include "v2vlp_types.h"
#include "v2vlp/participants/estimator.hpp"
#include "v2vlp/participants/fixed_light_tracker.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/publishers.hpp"

namespace v2vlp::participants {

msg::Beacon to_msg(const BeaconData& beacon);
BeaconData from_msg(const msg::Beacon& beacon);
msg::PhotodiodeSample to_msg(const PhotodiodeData& sample);
PhotodiodeData from_msg(const msg::PhotodiodeSample& sample);
// Fills range and bearing from the position; covariance_available from the estimate.
msg::RelativePose to_msg(const RelativePoseEstimate& pose);
msg::AbsolutePose to_msg(const AbsolutePoseEstimate& pose);
msg::GroundTruth to_msg(const GroundTruthData& truth);
msg::StationInfo to_msg(const StationInfoData& info);

// Mount boresight: yaw offset (radians, CCW) <-> degrees added to the heading (clockwise), [0, 360).
double boresight_yaw_to_deg(double boresight_rad);
double boresight_deg_to_yaw(double boresight_deg);

}  // namespace v2vlp::participants
