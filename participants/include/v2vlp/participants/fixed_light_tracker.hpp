#pragma once
// A vehicle's own position from fixed lights overhead (seed 001): the readings of its roof
// photodiode of lights in a known map (tunnel, garage, street lights) are grouped by instant and
// located by FixedLightLocator. Free of DDS: LocalizationService feeds it the photodiode samples
// whose transmitter is a light of its map, and publishes the fixes on "v2vlp/absolute_pose".
//
// The readings of one instant share their time stamp (one frame of the roof photodiode); the
// instant is located when the first reading of a later instant arrives (or on flush()). Bad
// input is counted, never thrown: non-finite values, another detector than the roof's, a
// reading older than the open instant (late), the same light twice in one instant.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/fixed_lights.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"

namespace v2vlp::participants {

struct AbsolutePoseEstimate {
  std::uint32_t station_id = 0;
  double time_s = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // the roof detector (vehicle centre), world ENU [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  int lights_used = 0;
  std::string method = "fixed_lights";
  std::string status = "ok";
};

struct FixedLightTrackerOptions {
  // The noise the readings are weighted with (as the windowed estimator's receivers).
  ShotThermalParams receiver_noise = WindowPoseEstimatorOptions::default_receiver_noise();
  // A fix whose worst-axis standard deviation exceeds this is not published (counted as
  // uncertain), as the windowed estimator's rule: beyond 1 m it cannot tell the lane.
  double max_position_sigma_m = 1.0;
  FixedLightLocator::Options locator;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct FixedLightStats {
  std::uint64_t readings = 0;   // accepted into an instant
  std::uint64_t invalid = 0;    // non-finite time or reading
  std::uint64_t wrong_detector = 0;  // a light seen by another detector than the roof's
  std::uint64_t late = 0;       // older than the open instant: its instant was already located
  std::uint64_t duplicates = 0; // the same light twice in one instant (the first is kept)
  std::uint64_t instants = 0;   // located
  std::uint64_t fixes = 0;      // returned (status ok, within max_position_sigma_m)
  std::uint64_t degenerate = 0, not_converged = 0, no_observations = 0, uncertain = 0;
  FixedLightStats& operator+=(const FixedLightStats& o);
};

class FixedLightTracker {
 public:
  // ego: must carry a roof detector; lights: the map (FixedLightLocator's rules). Throws
  // std::invalid_argument naming what is wrong.
  FixedLightTracker(const VehicleConfig& ego, std::vector<FixedLight> lights, FixedLightTrackerOptions options = {});

  bool knows(std::uint32_t tx_station_id) const { return locator_.find(tx_station_id) != nullptr; }
  // A reading of a light of the map by this vehicle; returns the fix of the instant it closes.
  std::optional<AbsolutePoseEstimate> add(const PhotodiodeData& sample);
  std::optional<AbsolutePoseEstimate> flush();  // locates the open instant, if any
  const FixedLightStats& stats() const { return stats_; }

 private:
  std::optional<AbsolutePoseEstimate> close();
  std::uint32_t station_id_, roof_id_;
  FixedLightTrackerOptions options_;
  FixedLightLocator locator_;
  bool open_ = false;
  double open_time_ = 0.0;
  std::vector<FixedLightReading> readings_;
  FixedLightStats stats_;
};

}  // namespace v2vlp::participants
