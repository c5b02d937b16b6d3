#pragma once
// The windowed estimator for real traffic (DESIGN.md, "Beyond two samples").
//
// Unknown: the neighbour's pose in the ego's body frame at a reference time (the newest
// sample): centre position (x forward, y left) and relative heading. Every RSS sample of every
// (neighbour LED, ego photodiode) pair in the window is tied to that unknown by both vehicles'
// odometry (LocalTrajectory), and fitted by weighted least squares with a Huber loss, solved by
// Levenberg-Marquardt on the normal equations from several starts. A compass prior on the relative heading
// closes the problem when the geometry alone does not (a single light, no turn).
//
// The compasses' white noise: the heading changes inside the window come from each vehicle's
// smoothing polynomial, whose coefficients are uncertain. With a compass white sigma given, the
// coefficients c_1.. of both vehicles are nuisance states of the fit, with the polynomial fits'
// covariance as their prior (jointly with the heading prior, to which c_0 contributes): the
// light may correct them, and the reported covariance includes what they leave unknown.
//
// The odometry's noise: each vehicle integrates noisy displacements, so the relative position
// the odometry gives at an earlier instant is off by a random walk that is zero at the reference
// time and grows backwards. With its variance rate given, the walk's leading Karhunen-Loeve modes
// (Brownian motion on [0, T]: sin((k - 1/2) pi s / T)) are nuisance states with unit priors; what
// the modes leave is added to each reading's noise at the fitted pose. Without it, a precise
// receiver sees a fit whose chi-square is many times its degrees of freedom.
//
// The same estimator on one instant is the snapshot mode: a light cluster (seed 002: several
// LEDs at different mounts/boresights) or a multi-face receiver (seed 004: several differently
// oriented photodiodes) determines the position without any rotation.
//
// Expected numerical outcomes are statuses; only invalid configuration throws.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/trajectory.hpp"
#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp {

// One photodiode reading of one neighbour LED.
struct RssObservation {
  double time_s = 0.0;
  std::uint32_t detector_id = 0;  // the ego's detector
  std::uint32_t led_id = 0;       // the neighbour's emitter
  double rss_w = 0.0;
};

// The neighbour's pose in the ego's body frame at the reference time.
struct RelativeState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // neighbour centre: x forward, y left [m]
  double heading = 0.0;                                // neighbour yaw - ego yaw, (-pi, pi]
};

// Everything one window update needs. The pointers are borrowed for the call.
struct WindowProblem {
  const VehicleConfig* neighbour = nullptr;        // its emitters
  const LocalTrajectory* ego_motion = nullptr;     // ego pose at t relative to t_ref
  const LocalTrajectory* neighbour_motion = nullptr;
  std::vector<RssObservation> observations;
  double reference_time_s = 0.0;
  // Compass prior on the relative heading: mean (neighbour minus ego, any learned bias removed)
  // and standard deviation [rad]. sigma <= 0 or infinite: no prior. With compass_white_sigma > 0
  // this sigma is the part the compasses' white noise does not explain (the relative bias): the
  // smoothed white noise of both c_0 is added by the estimator.
  double heading_prior_mean = 0.0;
  double heading_prior_sigma = 0.0;
  // White noise of one compass reading of either vehicle [rad]. 0: the trajectories' heading
  // changes are taken as exact (no nuisance states).
  double compass_white_sigma = 0.0;
  // Variance rate of the random walk of the odometry's relative position, per axis [m^2/s]: each
  // vehicle's displacement variance per beacon over its beacon period, the two vehicles added.
  // 0: the displacements are taken as exact (no odometry states).
  double odometry_variance_rate = 0.0;
};

class WindowEstimator {
 public:
  struct Options {
    // Normalised residual (in noise sigmas) beyond which the loss grows linearly (Huber):
    // one reading hit by a passing reflection or a clipped frame cannot drag the fit.
    double huber_threshold = 3.0;
    int max_function_evaluations = 200;  // per start, of the pose-only fit
    // Two local minima whose cost (-2 ln likelihood) differs by less than this, and that lie farther apart
    // than ambiguity_separation_m, make the output ambiguous (both are reported).
    double ambiguity_delta_chi2 = 4.0;
    double ambiguity_separation_m = 0.5;
    // Solutions closer than this (centre to centre) are physically impossible: discarded.
    double min_range_m = 0.5;
    // Default starts when the caller gives none: this many bearings across each detector's FoV
    // (the range from the reading at each), of which the refined_starts that fit best are
    // refined by LM. Two of those in each basin keeps mirror minima visible.
    int default_start_bearings = 36;
    int refined_starts = 8;
    // Readings with a predicted or measured value at or above this are saturated: dropped.
    double saturation_w = 1e300;
    // > 0: the readings of each (detector, LED) pair within each bucket of this length (counted
    // back from the reference time) are fitted as one row: their mean, its noise over
    // sqrt(count), predicted as the mean of the model at two instants t_m -+ s (the mean and
    // standard deviation of their times; exact for a light that changes quadratically in time,
    // where the model at t_m alone errs by h'' s^2 / 2: up to 10 sigma for a multi-face receiver
    // 3 m behind). What it gives up is the slope inside each bucket, a share ~(bucket / window)^2
    // of the information (0.25 % for 50 ms of 1 s). Five readings at 100 Hz become one row of two
    // points: each linearisation is 2.5-5 times cheaper. Result::chi2 and degrees_of_freedom stay
    // the readings' (what each bucket's readings show beyond their mean is added), so that a
    // threshold on chi2 / dof means what it means without merging. 0 (the default): every
    // reading is a row.
    double merge_readings_s = 0.0;
    // Karhunen-Loeve modes of the odometry walk carried as nuisance states (two each: x and y),
    // 0..4. The first k modes hold 81, 90, 93, 95 % of the walk's variance; the rest is added to
    // the readings' noise.
    int odometry_modes = 4;
    // update()'s fast path (a tracker's next window): Gauss-Newton on the full state from the
    // carried one, each step shorter than the last, at most track_max_linearisations of them.
    // Converged when what the steps leave is below track_converged_sigmas in the window's own
    // information metric: a step (applied) that small, or from the second step on, one below ten
    // times it whose square over the previous step is (the steps contract by 0.02-0.07 each in
    // the window benchmark, up to 0.25 in the urban replay, so that is about what the applied step
    // leaves); the chi-square is then the linear model's at its end.
    // The error left is ~1e-3 of the estimate's standard deviation typically, at most ~1e-2.
    // A carried state far out takes more than four steps (3 % of the urban replay's tracked
    // updates, 1 PD); a fallback costs ~20 linearisations.
    // The carried pose must lie within track_max_step_sigmas of the first step's target (its
    // marginal metric): a window slid by 0.1 s moves it by ~2 typically, 10 at the 95th
    // percentile and up to ~36 in the urban replay (its heading polynomials move with ten new
    // compass readings; a cm-precise multiface fix moves by more sigmas than a single one), and
    // every such start converged to the full search's minimum within 0.1 mm; a jump or a wrong
    // basin moves it by far more.
    // The chi-square must be within track_max_chi2_sigmas standard deviations of its
    // expectation: a minimum that does not explain the readings gets the full search.
    int track_max_linearisations = 8;
    double track_max_step_sigmas = 40.0;
    double track_max_chi2_sigmas = 5.0;
    double track_converged_sigmas = 1e-2;
  };

  enum class Status {
    ok,
    ambiguous,       // two distinct minima fit about equally well: both in `alternatives`
    not_converged,   // LM stopped without meeting its tolerances
    degenerate,      // the readings do not determine the pose (singular information)
    no_observations  // nothing usable in the window (unknown ids, saturated, non-finite)
  };

  struct Result {
    Status status = Status::no_observations;
    RelativeState state;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());  // x, y, heading
    // Sum of the readings' squared normalised residuals (without the robust loss). Merged rows
    // (Options::merge_readings_s): theirs, plus each bucket's readings' deviations from their
    // mean beyond its slope and curvature in time (the shares of those two imputed).
    double chi2 = 0.0;
    // -2 ln(likelihood) up to a constant: chi2 plus the log of the noise the odometry remainder
    // adds (which depends on the state). Minima are ranked, and called ambiguous, by it.
    double cost = 0.0;
    int observations_used = 0;  // readings (merged ones counted each)
    int rows = 0;               // residual rows fitted: fewer than observations_used when merged
    int degrees_of_freedom = 0;  // readings (rows, and merged readings' own) plus prior rows less the states
    int evaluations = 0;
    std::vector<RelativeState> alternatives;  // other minima, best first (ambiguous outputs)
    // Information on the relative heading carried by the readings alone (the prior left out,
    // the position marginalised) [1/rad^2]: ~0 on a straight road, large through a turn. This is
    // what lets a RelativeHeadingBias learn the compasses' bias.
    double heading_information_from_light = 0.0;
    // Standard deviation of the prior on the relative heading as used (bias and both compasses'
    // smoothed white noise) [rad]; infinite without a prior.
    double heading_prior_sigma = std::numeric_limits<double>::infinity();
    int nuisance_states = 0;  // heading polynomial coefficients and odometry modes fitted beside x, y, heading
    // Their values at the minimum, as a tracker carries them to its next window (Carried).
    struct Nuisance {
      double reference_time_s = std::numeric_limits<double>::quiet_NaN();
      // Each vehicle's heading polynomial as the fit corrected it: c_1.. of powers of
      // (t - reference_time_s) [rad/s^j]. A physical quantity, unlike the states themselves (the
      // corrections to one window's polynomial fit, which moves with every compass reading).
      Eigen::VectorXd ego_heading, neighbour_heading;
      Eigen::VectorXd odometry_modes;  // x and y of each mode (unit prior)
    } nuisance;
    bool tracked = false;  // update()'s fast path produced it (no search beyond the carried state)
    std::string message;
  };

  // A tracker's previous estimate, carried to the new window's reference time.
  struct Carried {
    // Carried by the new window's trajectories as fitted (carry_relative_state). With the
    // nuisance below, update() carries it again from nuisance.reference_time_s by the motion as
    // those states correct it, so that pose and states agree (a Gauss-Newton step fewer).
    RelativeState state;
    // The previous Result::nuisance: the heading polynomials are re-expressed about the new
    // reference time and against the new fits; the odometry modes are taken as they are (the
    // windows overlap almost entirely); any part of another size (the model changed): zeros.
    Result::Nuisance nuisance;
    std::vector<RelativeState> alternatives;  // the previous result's other minima
  };

  // ego: the receiving vehicle (its detectors); noise: the receiver noise parameters used to
  // weight the readings. Throws std::invalid_argument on invalid options or configuration.
  WindowEstimator(const VehicleConfig& ego, const ShotThermalParams& noise);
  WindowEstimator(const VehicleConfig& ego, const ShotThermalParams& noise, const Options& options);

  // Fits the window from each start (and, when none is given, from a default fan of starts).
  Result estimate(const WindowProblem& problem, const std::vector<RelativeState>& starts = {}) const;

  // A tracker's next window: the result of estimate(problem, {carried.state, alternatives...}),
  // found in a few linearisations when the carried state is already near this window's minimum
  // (Options::track_*; Result::tracked), and by that full procedure otherwise (an ambiguous
  // previous result, a jump, a poor fit, no convergence; after a poor fit the fast path's minimum
  // stands for the carried start's own refinement). The fast path searches no other basin:
  // it gives the carried minimum, refined, where the full procedure might also report a second
  // one found from the pose-only fit.
  Result update(const WindowProblem& problem, const Carried& carried) const;

  // Cramer-Rao bound of the same model at a given true state: (J^T W J + prior)^-1, rows and
  // columns x, y, heading (the nuisance states marginalised, the truth's at zero). Every reading
  // is its own row here, whatever Options::merge_readings_s: the bound is the readings', not the
  // fit's. Infinite diagonal when the information is singular.
  Eigen::Matrix3d crlb(const WindowProblem& problem, const RelativeState& truth) const;

  // The model's noiseless reading for one observation at a state, or the noise offset when no
  // light arrives; NaN for unknown ids. Exposed so tests and simulators share the one model.
  double predict(const WindowProblem& problem, const RssObservation& obs, const RelativeState& state) const;

  const Options& options() const { return options_; }

  struct Prepared;  // per-call precomputation (implementation detail)

 private:
  struct DetectorModel {
    MountedDetector mounted;
    ShotThermalNoise noise;
    Eigen::Vector2d boresight;  // unit vector of mounted.boresight_rad
  };
  const DetectorModel* find_detector(std::uint32_t id) const;
  // merge: as Options::merge_readings_s says (false: every reading a row).
  void prepare(const WindowProblem& problem, Prepared& p, std::string* why_empty, bool merge = true) const;
  static Prepared& scratch();  // this thread's, reused by update() and estimate()
  std::vector<RelativeState> default_starts(const WindowProblem& problem, const Prepared& prep) const;
  // known_minimum: the fast path converged from the carried start to a full-state minimum
  // (Prepared::tracked_minimum) whose chi-square is too high. It is one of the search's minima,
  // in place of the carried start's own refinement; the pose fits from the starts are refined
  // as usual.
  Result search(const WindowProblem& problem, Prepared& prep, const std::vector<RelativeState>& starts, Result res,
                bool known_minimum = false) const;
  enum class TrackOutcome { tracked, poor_fit, failed };
  TrackOutcome track(const WindowProblem& problem, Prepared& prep, const Carried& carried, Result* res) const;

  std::vector<DetectorModel> detectors_;
  Options options_;
};

const char* to_string(WindowEstimator::Status status);

// The neighbour's pose known at t_prev (in the ego frame at t_prev) carried to the reference time
// of the trajectories by both vehicles' motion: a tracker's start for its next window.
RelativeState carry_relative_state(const RelativeState& at_prev, double t_prev, const LocalTrajectory& ego,
                                   const LocalTrajectory& neighbour);

}  // namespace v2vlp
