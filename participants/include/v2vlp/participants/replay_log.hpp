#pragma once
// A recorded log for `v2vlp vehicle --replay DIR`, free of DDS:
//   DIR/beacons.csv    time_s,station_id,heading_deg,disp_forward_m,disp_left_m
//                      [optional: heading_std_deg,speed_mps,yaw_rate_deg_s,disp_std_m]
//   DIR/photodiode.csv time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w
// The displacement is the vehicle centre's since this station's previous row, in the body frame
// of that previous row (the first row of a station has none). A malformed row or field is an
// error naming file, line and field, collected in `errors`; the other rows are kept.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/participants/frame_matcher.hpp"

namespace v2vlp::participants {

struct ReplayEvent {
  double time_s = 0.0;
  bool is_beacon = false;
  BeaconData beacon;       // when is_beacon
  PhotodiodeData sample;   // otherwise
};

struct ReplayLog {
  std::vector<ReplayEvent> events;  // both files merged, in time order (file order for ties)
  std::vector<std::string> errors;  // "<file>:<line>: field '<name>': <reason>"
  std::size_t beacons = 0, samples = 0;
};

// Beacons take the fleet's size and emitters for their station (a station not in the fleet is a
// row error). Throws std::runtime_error when a file cannot be opened or its header lacks a
// required column.
ReplayLog read_replay_log(const std::string& dir, const std::vector<VehicleConfig>& fleet);

}  // namespace v2vlp::participants
