#pragma once
// Frame matching, free of DDS: beacons and photodiode samples in (plain structs with the wire's
// units), matched samples out. For each photodiode sample the matcher takes the transmitting
// neighbour's heading and odometry at the sample's time by interpolation between the bracketing
// beacons, and this vehicle's own the same way. Samples that arrive before the beacon that closes
// their bracket wait (bounded) until it comes.
//
// Every rejected input is dropped with a counted reason (see InputStats) and reported through a
// rate-limited log; nothing here throws on data. Invalid options or an invalid ego configuration
// throw std::invalid_argument at construction.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::participants {

// Beacon content with the wire's units (heading in degrees clockwise from north). Also what
// BeaconPublisher publishes.
struct BeaconData {
  std::uint32_t station_id = 0;
  double time_s = 0.0;
  double heading_deg = 0.0;                 // [0, 360)
  double heading_std_deg = 12.7;            // msg::HEADING_STD_UNAVAILABLE_DEG
  double speed_mps = 163.83;                // msg::SPEED_UNAVAILABLE_MPS
  double yaw_rate_deg_s = 327.67;           // msg::YAW_RATE_UNAVAILABLE_DEG_S
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();  // forward, left; body frame of the previous beacon
  double displacement_std_m = -1.0;         // < 0: no displacement available
  // The displacements summed in world axes (the wire's odom_*): differences of two beacons of
  // one epoch are the odometry between them even when beacons in between were lost.
  Eigen::Vector2d odometer_m = Eigen::Vector2d::Zero();
  double odometer_variance_m2 = -1.0;       // < 0: no odometer (msg::ODOMETER_UNAVAILABLE_M2)
  std::uint32_t odometer_epoch = 0;
  double length_m = 102.3;                  // msg::VEHICLE_LENGTH_UNAVAILABLE_M
  double width_m = 6.2;                     // msg::VEHICLE_WIDTH_UNAVAILABLE_M
  std::vector<MountedEmitter> emitters;     // boresight_rad: yaw offset (CCW), converted at the wire

  bool displacement_available() const { return displacement_std_m >= 0.0; }
  bool odometer_available() const { return odometer_variance_m2 >= 0.0; }
};

// A beacon for `vehicle` (its id, size and emitters) with the given state.
BeaconData make_beacon(const VehicleConfig& vehicle, double time_s, double heading_deg,
                       const Eigen::Vector2d& displacement_m, double displacement_std_m);

// One photodiode reading, as on the wire.
struct PhotodiodeData {
  std::uint32_t rx_station_id = 0;
  std::uint32_t detector_id = 0;
  std::uint32_t tx_station_id = 0;
  std::uint32_t led_id = 0;
  double time_s = 0.0;
  double rss_w = 0.0;
};

// A photodiode sample with both vehicles' state at its time (code conventions: yaw in radians).
struct MatchedSample {
  double time_s = 0.0;
  std::uint32_t rx_station_id = 0, detector_id = 0, tx_station_id = 0, led_id = 0;
  double rss_w = 0.0;
  double tx_yaw = 0.0, rx_yaw = 0.0;  // vehicle yaws at time_s
  // Vehicle centres at time_s, integrated from the beacons' displacements: world axes (from the
  // compass headings), origin arbitrary per station and odometry segment. Two samples' odometry
  // compares only when their segments match; segment 0 means "no odometry at this time".
  Eigen::Vector2d tx_odometry = Eigen::Vector2d::Zero(), rx_odometry = Eigen::Vector2d::Zero();
  std::uint64_t tx_segment = 0, rx_segment = 0;
  // Variance per axis the odometry has accumulated since its segment began [m^2]: the sum of the
  // beacons' displacement_std_m squared (interpolated like the position). The difference between
  // two samples of one segment is the variance of the odometry between them.
  double tx_odometry_variance = 0.0, rx_odometry_variance = 0.0;
  // The beacon whose compass heading turned the odometry reaching time_s into world axes (the
  // one that starts the beacon interval holding time_s; at a beacon's own time, the one before
  // it): its time and that yaw. NaN time: no odometry reaches time_s. R(-yaw) turns an odometry
  // difference inside that interval back into that beacon's body frame without the compass noise
  // the interpolated yaw mixes in (LocalTrajectory's BeaconSample::displacement_frame_time_s).
  double tx_odometry_frame_time_s = std::numeric_limits<double>::quiet_NaN();
  double rx_odometry_frame_time_s = std::numeric_limits<double>::quiet_NaN();
  double tx_odometry_frame_yaw = 0.0, rx_odometry_frame_yaw = 0.0;
  // Each vehicle's beacons (oldest first) at or after beacons_since_s and before time_s, where
  // beacons_since_s is the time of the previous sample of this neighbour the matcher completed
  // (NaN: none, and both lists are empty). Where the light had a gap, the odometry between two
  // samples spans several beacon intervals, each turned into world axes by its own compass
  // reading: with these, a window splits such a step at the beacons and turns each part back
  // into its own beacon's frame (as *_odometry_frame_* do inside one interval). Empty for every
  // sample but the first of its time, and for most of those: only a beacon since the previous
  // instant fills them.
  struct Beacon {
    double time_s, yaw;
    Eigen::Vector2d odometry;
    std::uint64_t segment;
    double variance;
  };
  double beacons_since_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<Beacon> tx_beacons, rx_beacons;
  MountedEmitter emitter;    // from the neighbour's latest beacon
  MountedDetector detector;  // from the ego configuration
};

enum class RejectReason : int {
  non_finite,            // NaN or inf in a field
  non_positive,          // power, Lambertian order or RSS <= 0
  heading_out_of_range,  // heading outside [0, 360)
  out_of_order,          // older than the previous input of the same station or link (by at most history_s)
  duplicate,             // same time as the previous input of the same station or link
  stale,                 // older than the beacon history kept for the station, or a neighbour's
                         // beacon older than the ego's clock minus history_s
  gap,                   // no bracketing beacons within the configured gap / wait
  unknown_neighbour,     // no beacon from the transmitting station (yet, or any more)
  unknown_emitter,       // the neighbour's beacons do not list this LED
  unknown_detector,      // the ego configuration has no such photodiode
  wrong_receiver,        // a sample of another vehicle's photodiode
  no_own_heading,        // no beacon of the ego vehicle itself to take its heading from
  overflow,              // too many samples waiting for beacons
  count_
};
inline constexpr std::size_t kRejectReasonCount = static_cast<std::size_t>(RejectReason::count_);
const char* to_string(RejectReason reason);

struct InputStats {
  std::uint64_t beacons_received = 0;
  std::uint64_t beacons_accepted = 0;
  std::uint64_t samples_received = 0;
  std::uint64_t samples_matched = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};
  // Stations whose clock restarted: beacons that jumped back by more than history_s (the ego's
  // confirmed by its next beacon). The station's history restarts; the ego's restarts everything.
  std::uint64_t time_resets = 0;
  // Neighbours forgotten because their beacons stopped (none for history_s of the ego's time).
  std::uint64_t neighbours_expired = 0;

  std::uint64_t count(RejectReason r) const { return rejected[static_cast<std::size_t>(r)]; }
  std::uint64_t rejected_total() const;
};

// Where log lines go (one line per call, no trailing newline).
using LogSink = std::function<void(const std::string&)>;
LogSink stderr_log_sink();

// Logs a rejection the first time a (reason, station) occurs, then at most once per interval
// with the number suppressed in between. Bounded memory: beyond max_keys new keys go unlogged
// (they are still counted by the caller).
class RejectLog {
 public:
  using Clock = std::function<double()>;  // seconds, monotonic
  RejectLog(LogSink sink, double min_interval_s, Clock clock = {}, std::size_t max_keys = 4096);
  void report(RejectReason reason, std::uint32_t station_id, const std::string& detail);
  // The same rate limit for a line that is no rejection (its own key per station).
  void note(std::uint32_t station_id, const std::string& line);

 private:
  void emit(int key, std::uint32_t station_id, const std::string& line);
  struct Entry { double last_logged = 0.0; std::uint64_t suppressed = 0; };
  LogSink sink_;
  double min_interval_s_;
  Clock clock_;
  std::size_t max_keys_;
  std::map<std::pair<int, std::uint32_t>, Entry> entries_;
};

struct FrameMatcherOptions {
  // Two consecutive beacons of one station farther apart than this are not interpolated between:
  // 0.5 s = 5 periods of a 10 Hz beacon, several lost beacons in a row. The odometry chain
  // restarts after such a gap.
  double max_beacon_gap_s = 0.5;
  // Beacons kept per station; a sample older than the oldest is stale. A neighbour whose newest
  // beacon is this much older than the ego's newest (or newer: a clock the ego's samples cannot
  // be matched against) is forgotten: its beacons stopped. Times are the sources' (no wall
  // clock): the ego's own beacons are the reference, so that a neighbour's bad clock cannot
  // expire the others (before the ego's first beacon: the newest beacon of any station).
  // A station's beacon more than this before its previous one is a restarted clock: its history
  // restarts, counted as a time reset (the ego's when its next beacon continues from the jump,
  // else the jumped one was a late straggler: stale). A smaller jump back stays an out_of_order
  // rejection until the time has caught up; a sample more than this before its link's previous
  // one is stale (the ego's restart, confirmed, restarts every link).
  double history_s = 3.0;
  // A sample newer than a station's newest beacon waits for the next one; it is dropped (gap)
  // when a sample this much newer has arrived meanwhile. One beacon gap: the next beacon is late.
  double max_wait_s = 0.5;
  // Samples waiting at most (beyond: overflow). 100 Hz x 4 links x max_wait_s with margin.
  std::size_t max_pending = 4096;
  // Rejections of one (reason, station) are logged at most once per this interval.
  double log_interval_s = 10.0;
};

class FrameMatcher {
 public:
  // Throws std::invalid_argument on invalid options or an invalid ego detector.
  FrameMatcher(VehicleConfig ego, FrameMatcherOptions options = {}, LogSink log = stderr_log_sink(),
               RejectLog::Clock clock = {});

  // Both return the samples that became complete with this input (in arrival order).
  std::vector<MatchedSample> add_beacon(const BeaconData& beacon);
  std::vector<MatchedSample> add_sample(const PhotodiodeData& sample);

  const InputStats& stats() const { return stats_; }
  const VehicleConfig& ego() const { return ego_; }
  const FrameMatcherOptions& options() const { return options_; }
  // Stations (other than the ego) whose beacons are currently held.
  std::vector<std::uint32_t> neighbours() const;
  std::size_t pending() const { return pending_.size(); }

  // Why a station's state was dropped (take_ended).
  enum class EndReason { expired, time_reset };
  struct StationEnd {
    std::uint32_t station_id;
    EndReason reason;
  };
  // The stations whose state the matcher dropped since the last call, in order: neighbours whose
  // beacons stopped, and stations (the ego included) whose clock restarted. A restart of the
  // ego's clock also drops every waiting sample and restarts every link: what was matched before
  // it is in another time base. Their poses end there (LocalizationService disposes them).
  std::vector<StationEnd> take_ended();
  // Drops a neighbour's state now (its writer disposed its beacon instance: the vehicle left).
  // Later beacons of it start a fresh station. False when it was not held (or is the ego).
  bool forget(std::uint32_t station_id);

 private:
  struct BeaconRecord {
    double time_s;
    double yaw;
    Eigen::Vector2d odometry;
    std::uint64_t segment;  // 0: odometry unknown from here back to the previous beacon
    double variance;        // accumulated along the segment [m^2 per axis]
    // The beacon's own odometer as sent (has_odometer false: none).
    bool has_odometer = false;
    Eigen::Vector2d odometer = Eigen::Vector2d::Zero();
    double odometer_variance = 0.0;
    std::uint32_t odometer_epoch = 0;
  };
  struct Station {
    std::deque<BeaconRecord> beacons;
    std::vector<MountedEmitter> emitters;
  };
  struct StationState {  // one station's state interpolated at a sample time
    double yaw;
    Eigen::Vector2d odometry;
    std::uint64_t segment;
    double variance;
    double frame_time_s, frame_yaw;  // MatchedSample::*_odometry_frame_*
  };
  enum class Lookup { ok, pending, rejected };

  void reject(RejectReason reason, std::uint32_t station, const std::string& detail);
  // Matches one sample against both stations' histories.
  Lookup try_match(const PhotodiodeData& s, MatchedSample& out);
  Lookup interpolate(std::uint32_t station_id, double t, StationState& out);
  // Matches the waiting samples that can now be matched (only_tx: only that neighbour's).
  void drain_pending(std::vector<MatchedSample>& out, std::optional<std::uint32_t> only_tx = std::nullopt);
  void forget_old_stations(double reference_time);
  // The source time neighbours are judged against: the ego's newest beacon time.
  double reference_time() const { return ego_seen_ ? ego_time_ : newest_beacon_time_; }
  bool reference_known() const { return ego_seen_ || newest_beacon_time_ > -1e300; }
  void restart_station(std::uint32_t station_id, double last_s, double now_s);
  // Records a beacon that passed every check (and completes what it can).
  void accept_beacon(const BeaconData& beacon, std::vector<MatchedSample>& out);
  bool drop_station(std::uint32_t station_id);

  VehicleConfig ego_;
  FrameMatcherOptions options_;
  RejectLog log_;
  InputStats stats_;
  std::map<std::uint32_t, Station> stations_;
  std::map<std::uint32_t, double> last_beacon_time_;  // of the stations held (bounded memory)
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, double> last_sample_time_;  // (detector, tx, led)
  std::map<std::uint32_t, double> last_matched_time_;  // per neighbour: MatchedSample::beacons_since_s
  std::deque<PhotodiodeData> pending_;
  std::vector<MountedEmitter> emitter_scratch_;  // accept_beacon's list being checked
  std::uint64_t next_segment_ = 1;
  double newest_beacon_time_ = -1e300;
  bool ego_seen_ = false;
  double ego_time_ = -1e300;
  std::vector<StationEnd> ended_;
  std::optional<BeaconData> ego_restart_;  // an ego beacon that jumped back, judged with the next
};

}  // namespace v2vlp::participants
