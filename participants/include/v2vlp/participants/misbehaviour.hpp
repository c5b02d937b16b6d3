#pragma once
// Misbehaviour detection, free of DDS: a neighbour whose claims (heading, displacement, LED
// parameters, all from its beacons) contradict physics or the light its LEDs actually send is
// flagged, counted, and excluded for a while: its poses are withheld and its samples kept from
// the estimators, so that nothing built on the claims reaches the relative-pose topic.
//
// Two kinds of evidence, per neighbour station:
//   - Kinematics, beacon by beacon (add_beacon): a heading that turns faster than a car can, a
//     displacement faster than a car drives, or a displacement sideways to the claimed heading.
//     One such beacon proves the stream is not one car's (two senders sharing an id, a forged
//     stream) or is a sensor glitch: the station is excluded from the previous beacon (whose
//     bracket the bad one closes) until exclusion_s after it.
//   - The light against the claims, fit by fit (add_fit, from WindowPoseEstimatorOptions::on_fit):
//     a fit whose chi-square per degree of freedom is far beyond the noise model while the light
//     locates the neighbour (wrong LED power, mounts or boresights), or whose relative heading
//     from the light contradicts the compasses' by many sigmas (a forged heading). One such fit
//     makes the neighbour suspect: its poses are withheld until a consistent fit; fits that stay
//     inconsistent for persistence_s flag it (a passing reflection spoils a window's fits for
//     about a window's length, not longer).
// After its exclusion a flagged neighbour is on probation: its poses wait until its fits agree
// with its claims again (one fit after a kinematic flag, probation_s of them after the light's).
// Poses are only ever built for station ids the light carried (the estimators see matched
// photodiode samples only): a station that sends beacons but whose id no light carries never
// gets a pose. Whether it "should" be in view cannot be judged: beacons carry no position.
//
// Times are the data's (beacon and sample times), not the wall clock. Memory is bounded by the
// stations heard within history_s. Nothing here throws on data; invalid options throw
// std::invalid_argument naming the field.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "v2vlp/participants/estimator.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"

namespace v2vlp::participants {

struct MisbehaviourOptions {
  bool enabled = true;

  // --- Kinematics ---------------------------------------------------------------------------
  // A car turns at most ~85 deg/s: the tightest turn (a centre path of ~4.5 m radius) taken at
  // the speed where the lateral acceleration reaches 1 g (6.6 m/s) turns at 1.47 rad/s. 90 deg/s
  // leaves a margin (SUMO's sharpest junction turns reach it for a beacon period, inside the
  // noise margin below); a car spinning out of control may exceed it, and is no reference then.
  double max_yaw_rate_rad_s = 1.5707963267948966;  // 90 deg/s
  // 252 km/h: beyond any traffic this system positions in (raise it for a race track).
  double max_speed_mps = 70.0;
  // The vehicle centre moves sideways to its heading by the slip angle. Kinematically a point l
  // ahead of the rear axle (which rolls without slip) moves at atan(l / R) to the heading, R the
  // turn radius: bounded with l = the vehicle's length (beacon length_m, at most 20 m, an
  // articulated lorry, also taken when unavailable) and R = displacement / heading change. On
  // top of that the tyres' own slip, up to ~5 deg at the limit of grip: 10 deg. Reversing is
  // allowed (the direction is folded). SUMO's junction turns (2 m/s at 50-90 deg/s) move the
  // centre ~30 deg sideways, inside the bound.
  double max_tyre_slip_rad = 0.17453292519943295;  // 10 deg
  double unknown_length_m = 20.0;
  // The direction of a displacement this short says little (noise, slow manoeuvring): unchecked.
  double min_direction_displacement_m = 0.1;
  // Direction checks only between beacons at most this far apart: over a longer interval the
  // chord of a path of changing curvature leaves the mean heading by more than the slip.
  double max_direction_gap_s = 0.25;
  // White noise of one compass reading [rad]: the window estimator's (0.5 deg). The constant bias
  // cancels in differences of one station's headings.
  double compass_white_sigma_rad = 0.008726646259971648;  // 0.5 deg
  // Noise margin of every kinematic bound, in standard deviations of what is compared (compass
  // white noise, declared displacement noise): 6 sigma is 2e-9 per check for Gaussian noise,
  // one false alarm in about ten months of one neighbour's 20 Hz beacons.
  double kinematic_sigmas = 6.0;

  // --- The light against the claims ---------------------------------------------------------
  // A fit whose chi-square per degree of freedom exceeds this contradicts the claimed LED
  // parameters, when the fit locates the neighbour within max_position_sigma_m (readings strong
  // enough to test the claims; the estimator publishes no fit less certain). With correct claims
  // the statistic is ~1 (the estimator already withholds fits above 4; honest forward-model drives
  // reach 4.5 at most). 50 stays clear of a daylight drive weighted with the night's background
  // (median 10, at most 39 per dof), while a power claimed 4x too high gives ~250 (median) on a
  // multi-face receiver behind two tail lights. SUMO's sharp junction turns, which the window's
  // heading polynomial cannot follow, exceed it too, for a second at most: hence persistence_s.
  double max_chi2_per_dof = 50.0;
  double max_position_sigma_m = 1.0;
  // A fit whose light-only relative heading differs from the compasses' by more than this many
  // standard deviations (the compass' bias prior and white noise, and the light's own) contradicts
  // the claimed heading: 6 sigma, as the kinematics (honest forward-model drives reach 3; a
  // heading claimed 30 deg off gives ~30). Judged only when the light knows the heading at least
  // a quarter as well as the prior (RelativeHeadingBias's bound on undoing a prior: the
  // estimate's errors amplified at most 4x).
  double max_heading_sigmas = 6.0;
  double min_light_to_prior_information = 0.25;
  // Inconsistent fits of one method flag the neighbour when they continue for this long: longer
  // than a window (1 s) plus a glitch's duration, so that a passing reflection, which spoils every
  // window holding it, suspends the neighbour's poses without flagging it. The longest run of
  // inconsistent fits in the demo's recorded SUMO traffic (four scenarios, both fleets, 64
  // vehicles' views) lasted 1.2 s.
  double persistence_s = 2.0;

  // --- Exclusion ----------------------------------------------------------------------------
  // A flagged neighbour is excluded until this long after its last violation: its poses are
  // withheld and its samples kept from the estimators. Longer than a window (1 s), so that the
  // estimators forget what they built on the suspect beacons (learned compass bias included) and
  // start afresh; short, so that an honest car with one glitch loses little (the exclusion and a
  // fresh window: ~2.5 s of poses). After it the neighbour is on probation: its poses are
  // withheld until its fits agree with its claims again. After a kinematic flag one consistent fit
  // suffices (a glitch passes); after a flag by the light, its fits must agree for probation_s on
  // end, any inconsistent one restarting the clock: 2.5x the evidence that flagged it, because
  // agreement in a geometry that cannot test the claim (a far or off-axis neighbour, whose range
  // trades against a wrong power) proves little. A liar whose lie stays testable is never released.
  double exclusion_s = 1.5;
  double probation_s = 5.0;
  // A station not heard from (beacon or fit) for this long is forgotten, once its exclusion has
  // ended (bounded memory). The frame matcher's beacon history: 3 s.
  double history_s = 3.0;
};

struct MisbehaviourStats {
  // Violations, every one counted.
  std::uint64_t heading_jumps = 0;          // consecutive beacons turning faster than max_yaw_rate_rad_s
  std::uint64_t speed_jumps = 0;            // a displacement faster than max_speed_mps
  std::uint64_t sideways = 0;               // a displacement sideways to the claimed heading
  std::uint64_t misfits = 0;                // fits far beyond the noise model (LED claims)
  std::uint64_t heading_disagreements = 0;  // fits whose light contradicts the claimed heading
  // Outcomes.
  std::uint64_t flagged = 0;          // exclusions begun (a station excluded again after it ended counts again)
  std::uint64_t poses_withheld = 0;   // poses of suspect or excluded neighbours not published
  std::uint64_t samples_withheld = 0; // matched samples of excluded neighbours kept from the estimators
  std::uint64_t fits_checked = 0;     // fits judged against the claims (consistent or not)

  std::uint64_t violations() const {
    return heading_jumps + speed_jumps + sideways + misfits + heading_disagreements;
  }
  MisbehaviourStats& operator+=(const MisbehaviourStats& o) {
    heading_jumps += o.heading_jumps;
    speed_jumps += o.speed_jumps;
    sideways += o.sideways;
    misfits += o.misfits;
    heading_disagreements += o.heading_disagreements;
    flagged += o.flagged;
    poses_withheld += o.poses_withheld;
    samples_withheld += o.samples_withheld;
    fits_checked += o.fits_checked;
    return *this;
  }
};

class MisbehaviourDetector {
 public:
  // ego_station_id: this vehicle (its own beacons are not judged). Throws std::invalid_argument
  // naming the field on invalid options.
  explicit MisbehaviourDetector(std::uint32_t ego_station_id, MisbehaviourOptions options = {});

  // A beacon the frame matcher accepted (in the matcher's order: time increasing per station).
  void add_beacon(const BeaconData& beacon);
  // A window or snapshot fit (WindowPoseEstimatorOptions::on_fit).
  void add_fit(const WindowFitReport& fit);
  // Whether a matched sample may go to the estimators (false: its neighbour is excluded at its
  // time; counted as samples_withheld).
  bool admit(const MatchedSample& sample);
  // The poses that may be published: those of suspect or excluded neighbours removed (counted).
  std::vector<RelativePoseEstimate> filter(std::vector<RelativePoseEstimate> poses);

  // The ego's clock restarted (the frame matcher's time reset): every time kept is of the old
  // time base, exclusions included (no new time falls in them), so all of it goes.
  void restart_clock() {
    stations_.clear();
    newest_s_ = -1e300;
  }

  // Diagnostics and tests: whether the station is excluded at time t / suspect now.
  bool excluded(std::uint32_t station_id, double time_s) const;
  bool suspect(std::uint32_t station_id) const;
  const MisbehaviourStats& stats() const { return stats_; }
  const MisbehaviourOptions& options() const { return options_; }

 private:
  struct LastBeacon {
    double time_s;
    double yaw;
    Eigen::Vector2d odometer;
    double odometer_variance;  // < 0: none
    std::uint32_t odometer_epoch;
  };
  struct Streak {  // consecutive inconsistent fits of one method
    double first_s, last_s;
  };
  struct Station {
    std::optional<LastBeacon> last;
    double last_heard_s = -1e300;
    // Excluded over [excluded_from_s, excluded_until_s] (data time).
    double excluded_from_s = 1e300, excluded_until_s = -1e300;
    std::optional<Streak> window, snapshot;
    // Flagged: its poses wait after the exclusion until its fits have been consistent for
    // probation_needs_s (0: one consistent fit) since consistent_since.
    bool probation = false;
    double probation_needs_s = 0.0;
    std::optional<double> consistent_since;
  };

  // Excludes the station from `from` until exclusion_s after `at` (counts a new exclusion), then
  // puts it on probation for `probation` seconds of consistent fits.
  void exclude(Station& st, double from, double at, double probation);
  void check_kinematics(Station& st, const BeaconData& b);
  void forget_old(double newest_s);

  std::uint32_t ego_;
  MisbehaviourOptions options_;
  MisbehaviourStats stats_;
  std::map<std::uint32_t, Station> stations_;
  double newest_s_ = -1e300;
  bool fits_seen_ = false;  // a window estimator reports its fits
};

}  // namespace v2vlp::participants
