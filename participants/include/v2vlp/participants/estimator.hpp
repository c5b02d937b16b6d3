#pragma once
// The estimator seam of LocalizationService, free of DDS: matched samples in, relative poses out.
// TwoSampleEstimator (the seed's two-sample solvers) here; the windowed least-squares estimator
// (WindowPoseEstimator) and CompositeEstimator in window_pose_estimator.hpp.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "v2vlp/localization/two_sample.hpp"
#include "v2vlp/participants/frame_matcher.hpp"

namespace v2vlp::participants {

// The neighbour's vehicle centre relative to the ego's, code conventions (radians, CCW).
struct RelativePoseEstimate {
  double time_s = 0.0;
  std::uint32_t ego_station_id = 0, neighbour_station_id = 0;
  Eigen::Vector2d position_body = Eigen::Vector2d::Zero();  // ego body frame: x forward, y left [m]
  double relative_yaw = 0.0;                                 // neighbour yaw - ego yaw, (-pi, pi]
  std::optional<Eigen::Matrix2d> covariance;                 // of position_body [m^2], when known
  std::string method;                                        // e.g. "rx_rotation"
  int candidates = 0;                                        // after the physical filters
  std::string status;                                        // "ok" or "ambiguous"
};

// The neighbour centre relative to the ego centre, from a LED -> photodiode vector:
// led_minus_pd_world = LED position - photodiode position, world axes; the yaws are the vehicles'.
RelativePoseEstimate centre_to_centre(const Eigen::Vector2d& led_minus_pd_world, const MountedEmitter& emitter,
                                      double tx_yaw, const MountedDetector& detector, double rx_yaw);

struct EstimatorStats {
  std::uint64_t samples = 0;          // matched samples fed in
  std::uint64_t unpaired = 0;         // no earlier sample made an informative pair with it
  std::uint64_t moved = 0;            // partners skipped because the relative position changed
  std::uint64_t solved = 0;           // pairs that gave a pose
  std::uint64_t degenerate = 0;       // solver statuses other than ok
  std::uint64_t no_solution = 0;
  std::uint64_t invalid = 0;
  // Windowed estimator (WindowPoseEstimator): fits attempted ("window" and "snapshot"), and the
  // outcomes that published nothing or published an ambiguous pose. `solved` counts its poses,
  // `degenerate` its degenerate fits, `invalid` its non-finite samples.
  std::uint64_t updates = 0;  // neighbour-updates: one neighbour's estimate renewed (its window and snapshot)
  std::uint64_t fits = 0;
  std::uint64_t ambiguous = 0;         // published with status "ambiguous"
  std::uint64_t not_converged = 0;      // also a range-change pair whose fixed point did not settle
  std::uint64_t no_observations = 0;   // no usable reading in the window
  std::uint64_t too_few_readings = 0;  // window below min_window_readings: not fitted
  std::uint64_t poor_fit = 0;          // chi-square per degree of freedom above the limit
  std::uint64_t uncertain = 0;         // position sigma above the limit: no fix worth publishing
  std::uint64_t stale = 0;             // older than the newest instant of its neighbour

  // Adds every counter of another estimator's (samples too).
  EstimatorStats& operator+=(const EstimatorStats& o);
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  // Poses that this sample completes (none, or one per solved pair / window).
  virtual std::vector<RelativePoseEstimate> add(const MatchedSample& sample) = 0;
  virtual EstimatorStats stats() const = 0;
  // The neighbour's stream ended (it left, its beacons stopped, or its clock restarted): drop
  // what is kept of it, so that nothing of it is published before its samples resume and it
  // starts afresh then. An estimator without per-neighbour state need not override it.
  virtual void forget(std::uint32_t /*neighbour_station_id*/) {}
  // Every stream ended (the ego's clock restarted): drop every neighbour's state.
  virtual void reset() {}
};

struct TwoSampleEstimatorOptions {
  // A pair's samples at most this far apart: the two-sample methods assume the relative position
  // did not change, which odometry checks only to its own accuracy over this horizon.
  double max_pair_dt_s = 1.0;
  // The LED -> photodiode vector (from both vehicles' odometry and headings) may change at most
  // this much between the two samples. 2 cm: the seed's rotation rig keeps the devices within
  // ~1 cm; beyond that the "unchanged position" assumption costs more than the solver's error.
  double max_relative_motion_m = 0.02;
  // A pair is informative when an LED or photodiode boresight turned at least this much. The
  // closed forms lose accuracy as 1/rotation; 3 deg keeps that loss below ~20x the compass noise.
  double min_rotation_rad = 0.05235987755982988;  // 3 deg
  // Range-change pairs (seed 000's fourth method), for links on which nothing turned: two samples
  // whose boresights turned at most max_range_change_rotation_rad, while both vehicles' odometry
  // moved the LED -> photodiode vector by at least min_range_change_m. The closed form assumes
  // the vector changed along itself (radial motion) with the orientations fixed; a pair whose
  // solution turns the vector by more than max_range_change_bearing_rad is refused.
  bool range_change = true;
  // 0.5 m: the closed form's range error is about (unmodelled gain change) / (2 eps / d), so an
  // eps of 5 % of the range keeps a 0.3 % gain change (1 deg of turn at 10 deg off-axis) to 3 %.
  double min_range_change_m = 0.5;
  // 1 deg: the turn the closed form ignores (it takes sample 2's yaws for both samples); twice
  // the compass noise of one beacon, so that straight driving with a real compass still pairs.
  double max_range_change_rotation_rad = 0.017453292519943295;
  // 2 deg: the bearing change of a non-radial motion changes the angular gain like a turn does.
  double max_range_change_bearing_rad = 0.03490658503988659;
  // At most one range-change pose per link in this period (a pair per sample would publish
  // 100 Hz of near-identical poses per LED): the window estimator's 10 Hz.
  double range_change_period_s = 0.1;
  // Solver options. The rotation threshold is lowered from the library's default: here one side
  // always turned by >= min_rotation_rad, and the other side's small turn (a compass jitter, the
  // end of a turn) is part of the model the both-rotation solver fits exactly, whereas the
  // one-side closed forms would take it as zero (a 1 mrad turn ignored is ~1 cm at 10 m).
  TwoSampleSolver::Options solver = default_solver_options();

  static TwoSampleSolver::Options default_solver_options() {
    TwoSampleSolver::Options o;
    o.rotation_threshold_rad = 1e-9;
    return o;
  }
};

// For each new matched sample, pairs it with the earlier sample of the same (LED, photodiode) link
// that has the largest boresight rotation among those within max_pair_dt_s whose relative position
// is unchanged, solves with the localization library's two-sample solvers (method from the data),
// and converts the preferred candidate to a centre-to-centre pose. Without such a partner, a link
// on which nothing turned but the range changed gives a range-change pair (options above).
class TwoSampleEstimator final : public PoseEstimator {
 public:
  // Throws std::invalid_argument on invalid options.
  explicit TwoSampleEstimator(TwoSampleEstimatorOptions options = {});
  std::vector<RelativePoseEstimate> add(const MatchedSample& sample) override;
  EstimatorStats stats() const override { return stats_; }
  void forget(std::uint32_t neighbour_station_id) override;
  void reset() override { links_.clear(); }
  std::size_t links() const { return links_.size(); }  // diagnostics and tests

 private:
  TwoSampleEstimatorOptions options_;
  EstimatorStats stats_;
  // A sample kept for pairing, with what every later sample compares against it (each would
  // otherwise turn both vehicles' mounts into world axes again: two sincos per kept sample).
  struct PastSample {
    MatchedSample sample;
    Eigen::Vector2d link_vector;  // LED -> photodiode, world axes (odometry origins)
    double led_yaw, pd_yaw;       // world yaws of the LED's and the photodiode's boresights
    // The same yaws unwrapped from sample to sample along the link's history, and the sample's
    // place in it: what the sliding ranges below are kept in.
    double led_unwrapped = 0.0, pd_unwrapped = 0.0;
    std::uint64_t sequence = 0;
  };
  // The extremes of a sliding window of values (monotone queues of (sequence, value)).
  class SlidingRange {
   public:
    void push(std::uint64_t sequence, double value);
    void expire_before(std::uint64_t first_kept);  // drops every value pushed before first_kept
    // The largest |value - v| over the values kept; 0 when none is.
    double farthest_from(double v) const;

   private:
    std::deque<std::pair<std::uint64_t, double>> max_, min_;  // decreasing / increasing values
  };
  struct Link {
    std::deque<PastSample> history;
    double last_range_change_s = -1e300;
    // The history's unwrapped yaws: when the new sample's are within min_rotation_rad of all of
    // them, no past sample pairs by rotation and the history is not scanned for one (on a straight
    // road, nearly every sample).
    SlidingRange led_yaws, pd_yaws;
    std::uint64_t next_sequence = 0;
  };
  // A range-change pose from the best partner in the link's history (the farthest moved), if any;
  // `paired`: a partner was found, and the outcome counted in stats_.
  // now: the new sample with its link vector and yaws (as it will be kept).
  std::optional<RelativePoseEstimate> range_change_pose(const PastSample& now, Link& link, bool& paired);
  std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, Link> links_;  // (detector, tx, led)
};

}  // namespace v2vlp::participants
