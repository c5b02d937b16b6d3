#pragma once
// Ground-truth trajectories of every station, interpolated at any time: linear in position,
// circular (shortest way round) in yaw. A time outside a station's span, or inside a gap
// between two truth samples wider than max_gap_s, has no truth: the caller counts it.

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "v2vlp/evaluation/inputs.hpp"
#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::evaluation {

class TruthTrajectories {
 public:
  struct Options {
    // Truth comes once per simulation step (0.05 s by default); a wider bracket means the
    // vehicle was absent (teleported, or left and came back) and is not interpolated across.
    double max_gap_s = 0.5;
    // Time stamps that went through DDS (nanosecond Time_t) and back to CSV may differ from
    // the bridge's by rounding; this much outside the span still counts as its end.
    double time_tolerance_s = 1e-6;
  };

  enum class Status { ok, unknown_station, outside_span, in_gap };
  struct Lookup {
    Status status = Status::unknown_station;
    Pose2 pose;  // valid when status == ok
  };

  // Throws std::invalid_argument when an option is negative or not finite.
  TruthTrajectories(const std::vector<TruthRow>& rows, Options options);
  explicit TruthTrajectories(const std::vector<TruthRow>& rows) : TruthTrajectories(rows, Options{}) {}

  Lookup at(std::uint32_t station, double time_s) const;
  std::size_t stations() const { return tracks_.size(); }

 private:
  struct Sample {
    double t, east, north, yaw;
  };
  Options options_;
  std::map<std::uint32_t, std::vector<Sample>> tracks_;  // sorted by time
};

const char* to_string(TruthTrajectories::Status s);

}  // namespace v2vlp::evaluation
