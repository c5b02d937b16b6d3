#pragma once
// Two-sample solvers (seed 000, Section 4, with the corrections of DESIGN.md).
//
// Two RSS samples of one LED at one photodiode, taken close enough in time that the
// relative position is unchanged (rotations) or that only the range changed (range change).
// Every solver returns *all* candidates that pass the physical filters, with a status; it
// never throws on measurement data: degenerate or inconsistent data is a status.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/channel.hpp"

namespace v2vlp {

enum class TwoSampleMethod { rx_rotation, tx_rotation, both_rotation, range_change };
enum class SolveStatus {
  ok,           // at least one candidate passed the physical filters
  degenerate,   // the data carries no position information (no rotation, P <= N, sin(delta) ~ 0)
  no_solution,  // the data is informative but no candidate passes the physical filters
  invalid,      // a non-finite or out-of-range input
};

const char* to_string(TwoSampleMethod method);
const char* to_string(SolveStatus status);

// Boresight yaws (radians, counter-clockwise from east, world frame) and readings of one
// LED -> photodiode link at samples 1 and 2.
struct TwoSampleMeasurement {
  double led_yaw1 = 0.0, pd_yaw1 = 0.0, rss1_w = 0.0;
  double led_yaw2 = 0.0, pd_yaw2 = 0.0, rss2_w = 0.0;
  std::optional<double> range_change_m;  // eps = d2 - d1 from the accelerometers, if known
};

struct TwoSampleCandidate {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // LED minus photodiode, world axes, at sample 2 [m]
  double range_m = 0.0;      // |position|, at sample 2
  double bearing_rad = 0.0;  // yaw of photodiode -> LED
  LinkAngles angles1, angles2;  // link angles at samples 1 and 2
};

struct TwoSampleSolution {
  SolveStatus status = SolveStatus::invalid;
  TwoSampleMethod method = TwoSampleMethod::rx_rotation;
  // Candidates after the physical filters, the preferred one first.
  std::vector<TwoSampleCandidate> candidates;
  // Real roots of the equation before the physical filters (admissible angles, minimum range).
  // For the closed forms this is 1 (2 for the range change's mirror pair).
  int roots_before_filters = 0;
  std::string message;  // why, when status != ok
};

class TwoSampleSolver {
 public:
  struct Options {
    // A boresight yaw change smaller than this counts as "no rotation" in the dispatcher. The
    // closed forms lose accuracy as 1/delta; at 1 mrad (0.057 deg) three digits are gone, and
    // below that the answer is rounding, not geometry.
    double rotation_threshold_rad = 1e-3;
    // Candidates closer than this are discarded (seed 000 §5.2: 1 cm).
    double min_range_m = 0.01;
    // Candidates farther than this are discarded (infinity: no limit).
    double max_range_m = 1e300;
    // Sub-intervals of the admissible arc scanned for sign changes before TOMS 748 refines each
    // bracket (both_rotation). Two roots closer than arc/scan_intervals can be missed.
    int scan_intervals = 256;
    // When false, both_rotation keeps every root with a real range, whatever its angles
    // (the "without physical constraints" count of seed 000 Fig. 7b).
    bool physical_filters = true;
  };

  // Throws std::invalid_argument on invalid options.
  explicit TwoSampleSolver(const Channel& channel);
  TwoSampleSolver(const Channel& channel, const Options& options);

  const Channel& channel() const { return channel_; }
  const Options& options() const { return options_; }

  // Picks the method from the data: a range change when eps is given and non-zero, else the
  // rotation method named by which boresights turned by more than rotation_threshold_rad.
  TwoSampleSolution solve(const TwoSampleMeasurement& m) const;

  // The photodiode rotates, the LED does not (uses led_yaw1 for both samples).
  // tan(theta1) = (1 - r cos(delta)) / (r sin(delta)),  r = (P1-N)/(P2-N), delta = D2 - D1.
  TwoSampleSolution solve_rx_rotation(const TwoSampleMeasurement& m) const;
  // The LED rotates, the photodiode does not (uses pd_yaw1 for both samples).
  // tan(phi1) = (r^(-1/m) - cos(e)) / sin(e),  e = L2 - L1, any real m > 0.
  TwoSampleSolution solve_tx_rotation(const TwoSampleMeasurement& m) const;
  // Both rotate: every root of (P1-N) cos^m(phi2) cos(theta2) = (P2-N) cos^m(phi1) cos(theta1)
  // over the arc of bearings where all four angles are admissible.
  TwoSampleSolution solve_both_rotation(const TwoSampleMeasurement& m) const;
  // Fixed orientations (sample 2's yaws), known eps: d2 = eps / (1 - sqrt((P2-N)/(P1-N))), then
  // the two mirror bearings with cos^m(phi) cos(theta) = (P2-N) d2^2 / K, the one closer to the
  // photodiode's boresight first (a neighbour is more often ahead of a detector than beside it).
  TwoSampleSolution solve_range_change(const TwoSampleMeasurement& m) const;
  // The range change at which solve_range_change's mirror pair merges at the maximum of the
  // angular gain: beyond it (|eps| larger, same sign) the readings ask for more light than any
  // bearing gives at d2 = eps / (1 - sqrt((P2-N)/(P1-N))), and there is no solution. Its sign is
  // that of the RSS decrease (receding: positive). nullopt when solve_range_change would fail
  // for every eps: a non-finite reading or sample-2 yaw, an RSS at or below the noise offset,
  // equal RSS, or no bearing facing both the LED and the photodiode. The other filters (range
  // limits, field of view) may refuse an eps inside this edge as well.
  std::optional<double> max_range_change(const TwoSampleMeasurement& m) const;

  struct GainPeak {
    double lo, hi;    // the bearings facing both, inset from the ends
    double bearing;   // where the angular gain is largest
    double log_gain;  // ln(cos^m(phi) cos(theta)) there
    double curvature;  // -d^2 ln(gain) / d bearing^2 there: m / cos^2(phi) + 1 / cos^2(theta)
  };
  // What every range change of one pair of readings shares: sample 2's yaws and the angular
  // gain's peak for them (nullopt: no bearing faces both). The two functions above compute it on
  // each call; one that solves a pair for many eps (a fixed point on eps) passes it instead. A
  // geometry of other yaws than m's is not used (computed anew): the answer is always m's.
  struct RangeChangeGeometry {
    double led_yaw2 = 0.0, pd_yaw2 = 0.0;
    std::optional<GainPeak> peak;
  };
  RangeChangeGeometry range_change_geometry(const TwoSampleMeasurement& m) const;
  TwoSampleSolution solve_range_change(const TwoSampleMeasurement& m, const RangeChangeGeometry& geometry) const;
  std::optional<double> max_range_change(const TwoSampleMeasurement& m, const RangeChangeGeometry& geometry) const;

 private:
  std::optional<GainPeak> gain_peak(double led_yaw, double pd_yaw) const;
  const std::optional<GainPeak>& peak_for(const TwoSampleMeasurement& m, const RangeChangeGeometry& geometry,
                                          std::optional<GainPeak>* own) const;
  TwoSampleCandidate make_candidate(double bearing, double range, const TwoSampleMeasurement& m) const;
  Channel channel_;
  Options options_;
};

}  // namespace v2vlp
