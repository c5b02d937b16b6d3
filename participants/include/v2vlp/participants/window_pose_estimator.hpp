#pragma once
// The windowed least-squares estimator (v2vlp::WindowEstimator) behind the PoseEstimator seam,
// free of DDS: matched samples in, "window" and "snapshot" poses out.
//
// Per neighbour station it keeps the last window_s of readings and, per distinct sample time (an
// "instant"), both vehicles' yaw and odometry as the frame matcher interpolated them. From these
// it rebuilds both vehicles' motion as pseudo-beacons (one per instant: the measured yaw, and the
// odometry displacement since the previous instant in that instant's body frame) and fits every
// reading of the window at the newest instant's time (each pair's readings merged per 50 ms by
// default: WindowPoseEstimatorOptions::solver). The window is cut where either vehicle's
// odometry segment changes (the matcher restarted the chain: positions do not compare across).
//
// An instant is complete when a reading of a later instant arrives (the matcher emits in time
// order per neighbour), so the estimate for an instant comes with the first sample after it.
// Every update_period_s of sample time per neighbour it estimates:
//   - "window": all readings of the window; warm started from the previous estimate carried to
//     the new reference time by the odometry, else (or when that fit is poor) the estimator's
//     default fan of starts; heading prior from the compasses at the reference time corrected by
//     a per-neighbour RelativeHeadingBias, which learns from each window that explains its
//     readings (bias_learning_max_chi2_sigmas).
//   - "snapshot": the newest instant alone, when it holds >= min_snapshot_readings readings of the
//     neighbour (a light cluster of seed 002, a multi-face receiver of seed 004).
// A pose is published when the status is ok or ambiguous, the fit explains the readings
// (chi-square per degree of freedom <= max_chi2_per_dof) and its position is known to
// max_position_sigma_m; every other outcome is counted.
//
// Each vehicle's headings in the window are smoothed by a polynomial (LocalTrajectory) whose
// coefficients, uncertain by the compass white noise, the estimator carries as nuisance states;
// so are the leading modes of the odometry's random walk, whose rate comes from the variance the
// beacons declare (displacement_std_m) over the window.

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/heading_bias.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/trajectory.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/localization/window_estimator.hpp"
#include "v2vlp/participants/estimator.hpp"

namespace v2vlp::participants {

// Standard deviation of a fit's position along its worst axis (the larger eigenvalue of the
// covariance's x-y block); NaN when that block is not finite.
double worst_position_sigma(const Eigen::Matrix3d& covariance);

// One fit as it happened: what the estimator solved and what came out.
struct WindowFitReport {
  const char* method;  // "window" or "snapshot"
  double time_s;       // the reference time
  std::uint32_t ego_station_id, neighbour_station_id;
  const WindowEstimator& solver;
  const WindowProblem& problem;
  const WindowEstimator::Result& result;
  bool published;
  // The compasses' relative heading at the reference time (neighbour minus ego, no learned bias
  // removed) and its standard deviation about the true one before any learning: the bias prior
  // (heading_bias_prior_sigma_rad) and both compasses' white noise as the fit smoothed it [rad].
  // What the vehicles claim, for a check of the claim against the light (MisbehaviourDetector).
  double compass_heading;
  double compass_heading_sigma;
};

struct WindowPoseEstimatorOptions {
  // Readings of the last window_s seconds (by sample time) are fitted together. 1 s at 100 Hz:
  // enough change of geometry on a road to separate range from bearing (issue 6's default).
  double window_s = 1.0;
  // One estimate per neighbour per this much sample time: 10 Hz, the beacon rate.
  double update_period_s = 0.1;
  // A window with fewer readings is not fitted (counted as too_few_readings): with one light and
  // one photodiode, three unknowns need several instants of changing geometry.
  int min_window_readings = 10;
  // The snapshot runs on an instant with at least this many readings of the neighbour: three
  // unknowns (x, y, relative heading); the compass prior makes it overdetermined by one.
  int min_snapshot_readings = 3;
  bool snapshot = true;  // also publish "snapshot" poses
  // The receiver noise that weights the readings: shot + thermal at night (51 uA background),
  // 0.5 A/W photodiodes, 10 MHz bandwidth, each RSS averaged over 12 preamble symbols (issue 6's
  // default sensors).
  ShotThermalParams receiver_noise = default_receiver_noise();
  // White noise of one compass reading [rad] (0.5 deg). The window estimator carries what the
  // smoothing of each vehicle's headings leaves of it as nuisance states (WindowProblem).
  double compass_white_sigma_rad = 0.008726646259971648;  // 0.5 deg
  // One compass reading per beacon: 20 Hz, the bridge's default beacon rate. The instants in
  // between carry interpolated headings, not new readings.
  double compass_period_s = 0.05;
  // The headings must fit the smoothing polynomial within this many compass sigmas (RMS): a
  // white-noise fit leaves <= 1; a turn the polynomial cannot follow leaves several degrees.
  double max_heading_residual_factor = 2.0;
  // Spread of the relative compass bias before any light [rad]: two vehicles' constant biases of
  // 0.5 deg each, sqrt(2) x 0.5 deg.
  double heading_bias_prior_sigma_rad = 0.012341341494884351;  // sqrt(2) * 0.5 deg
  // The bias is learned only from windows whose chi-square lies within this many standard
  // deviations of its expectation (chi2 <= dof + k sqrt(2 dof)). A window the model does not
  // explain (a turn the heading polynomial follows poorly, a passing reflection) measures the
  // heading with an error its information does not know of. In the urban demo's traffic
  // (replayed with the true biases known) the bias observations of windows within 2 sigmas had
  // errors over their claimed sigma of RMS 0.96-1.15; of windows 3-5 sigmas out, 2.0; beyond 5,
  // 3.8. Learnt from those, 7 % of the near poses came with a learned bias more than 1 deg off at
  // a claimed 0.3-0.5 deg, off by 5 sigma laterally for seconds on end. With the right model
  // ~3 % of windows exceed 2 sigmas (dof 40-175); in that traffic 25 % did.
  double bias_learning_max_chi2_sigmas = 2.0;
  // The previous estimate of a neighbour warm-starts the next window when it is at most this old
  // (and inside the new window, so that the odometry can carry it to the new reference time).
  double warm_start_max_age_s = 0.5;
  // A fit whose chi-square per degree of freedom exceeds this does not explain the readings
  // (a wrong basin, or motion the odometry did not capture): a warm fit this poor is redone from
  // the default fan, and a final fit this poor is not published (poor_fit). With correct weights
  // the statistic is ~1 +- sqrt(2/dof); 4 is far outside that for any window of >= 10 readings.
  double max_chi2_per_dof = 4.0;
  // The published covariance is the fit's, scaled by the variance factor a posteriori (chi-square
  // per degree of freedom) when the readings show it above 1: the fit's covariance holds when the
  // readings scatter as the noise model says, and a window whose readings scatter more (a turn
  // the heading polynomials follow poorly, a queue's odometry walk) is that much less certain
  // than it claims. The factor is its lower bound (chi2 - k sqrt(2 dof)) / dof with k =
  // covariance_chi2_allowance_sigmas, at least 1: with the right model the chi-square exceeds
  // its expectation by k = 2 of its standard deviations in ~2 % of windows, so a fit the model
  // explains keeps its covariance (scaled by the ratio itself, at a snapshot's few degrees of
  // freedom the noise alone inflated it: 5.0 -> 3.5 % of the urban demo's snapshot poses outside
  // their 95 % ellipse). false: the fit's covariance as it is.
  bool scale_covariance_by_chi2 = true;
  double covariance_chi2_allowance_sigmas = 2.0;
  // A pose whose position standard deviation along its worst axis exceeds this is no fix: not
  // published (counted as uncertain). A lane is 3.5 m wide; beyond 1 m the pose cannot say which
  // lane the neighbour drives in, and the fit is usually a far basin of noise-floor readings.
  double max_position_sigma_m = 1.0;
  // Memory bound per neighbour: the oldest instants beyond this are dropped (100 Hz x 1 s with
  // a wide margin for faster sensors).
  int max_instants = 1000;
  // Polynomial that smooths each vehicle's compass headings over the window.
  LocalTrajectory::Options trajectory;
  // The solver's options: its defaults, with each pair's readings merged per 50 ms (five at
  // 100 Hz: a window update takes about half the instructions, and the bound grows by ~0.3 %).
  WindowEstimator::Options solver = default_solver();
  // Called after every fit, published or not, inside add() on the caller's thread; it must not
  // call back into the estimator. For simulations that know the truth: the demo evaluates the
  // Cramer-Rao bound at the true pose and whether the chosen candidate is the true one.
  std::function<void(const WindowFitReport&)> on_fit;

  // The receivers weight their readings with the background they see (by day 15x the night's).
  void use_daylight_background() { receiver_noise.background_current_a = ShotThermalParams::day().background_current_a; }

  static WindowEstimator::Options default_solver() {
    WindowEstimator::Options o;
    o.merge_readings_s = 0.05;
    return o;
  }

  static ShotThermalParams default_receiver_noise() {
    ShotThermalParams p = ShotThermalParams::night();
    p.responsivity_a_per_w = 0.5;
    p.bandwidth_hz = 10e6;
    p.averaged_symbols = 12;
    return p;
  }
};

class WindowPoseEstimator final : public PoseEstimator {
 public:
  // ego: the receiving vehicle (its photodiodes). Throws std::invalid_argument naming the field
  // on invalid options or an ego without valid photodiodes.
  explicit WindowPoseEstimator(const VehicleConfig& ego, WindowPoseEstimatorOptions options = {});
  std::vector<RelativePoseEstimate> add(const MatchedSample& sample) override;
  EstimatorStats stats() const override { return stats_; }
  void forget(std::uint32_t neighbour_station_id) override;
  void reset() override;
  const WindowPoseEstimatorOptions& options() const { return options_; }
  // Neighbours currently tracked (diagnostics and tests).
  std::vector<std::uint32_t> neighbours() const;
  // The learned relative compass bias of a neighbour [rad] (nullopt when not tracked).
  std::optional<double> heading_bias_rad(std::uint32_t neighbour) const;

 private:
  struct Instant {
    double time_s;
    double rx_yaw, tx_yaw;
    Eigen::Vector2d rx_odometry, tx_odometry;
    std::uint64_t rx_segment, tx_segment;
    double rx_odometry_variance, tx_odometry_variance;
    std::vector<RssObservation> readings;  // none at a bridge instant (append_bridged)
    // Each vehicle's displacement since the previous instant: its pseudo-beacon's, formed once
    // (every window update that holds the instant asks for it). In the previous instant's body
    // frame (*_step), and in the body frame of the beacon whose compass turned it into world
    // axes, at *_frame_time_s (NaN: none), which the window takes when that beacon lies inside
    // it (LocalTrajectory::BeaconSample::displacement_frame_time_s).
    Eigen::Vector2d rx_step = Eigen::Vector2d::Zero(), tx_step = Eigen::Vector2d::Zero();
    Eigen::Vector2d rx_framed_step = Eigen::Vector2d::Zero(), tx_framed_step = Eigen::Vector2d::Zero();
    double rx_frame_time_s = std::numeric_limits<double>::quiet_NaN();
    double tx_frame_time_s = std::numeric_limits<double>::quiet_NaN();
  };
  struct Neighbour;
  // Appends the instant of a new sample after the neighbour's last one, with bridge instants at
  // the beacons between them (MatchedSample::tx_beacons), and each one's steps.
  void append_bridged(Neighbour& n, const MatchedSample& s, Instant next);
  struct Previous {
    double time_s;
    RelativeState state;
    std::vector<RelativeState> alternatives;
    WindowEstimator::Result::Nuisance nuisance;  // the fit's nuisance states, carried with the state
  };
  // The previous published snapshot and the instant it was fitted at (its compass and odometry
  // carry it to the next snapshot's instant).
  struct PreviousSnapshot {
    Instant at;  // without readings
    RelativeState state;
    std::vector<RelativeState> alternatives;
  };
  struct Neighbour {
    std::uint32_t ego_station_id = 0;
    std::deque<Instant> instants;
    VehicleConfig config;  // emitters as last seen in the matched samples
    double last_update_s = -1e300;
    std::optional<Previous> previous;
    std::optional<PreviousSnapshot> previous_snapshot;
    RelativeHeadingBias bias;
    explicit Neighbour(const RelativeHeadingBias& b) : bias(b) {}
  };

  static RelativeState carry_between_instants(const RelativeState& s, const Instant& from, const Instant& to);
  void update(std::uint32_t neighbour_id, Neighbour& n, std::vector<RelativePoseEstimate>& out);
  void estimate_window(std::uint32_t neighbour_id, Neighbour& n, std::vector<RelativePoseEstimate>& out);
  void estimate_snapshot(std::uint32_t neighbour_id, Neighbour& n, std::vector<RelativePoseEstimate>& out);
  // Publishes an acceptable result (true) or counts why not (false).
  bool accept(const WindowEstimator::Result& r, const char* method, double t, std::uint32_t ego, std::uint32_t neighbour,
              std::vector<RelativePoseEstimate>& out);
  void forget_old_neighbours(double newest_time_s);

  VehicleConfig ego_;
  WindowPoseEstimatorOptions options_;
  WindowEstimator solver_;
  EstimatorStats stats_;
  std::map<std::uint32_t, Neighbour> neighbours_;
  double newest_time_s_ = -1e300;
};

// Several estimators behind one seam: every sample goes to each, their poses are concatenated
// (in the order of the list). stats(): samples counted once, every other counter summed.
class CompositeEstimator final : public PoseEstimator {
 public:
  // Throws std::invalid_argument when the list is empty or holds a null estimator.
  explicit CompositeEstimator(std::vector<std::unique_ptr<PoseEstimator>> estimators);
  std::vector<RelativePoseEstimate> add(const MatchedSample& sample) override;
  EstimatorStats stats() const override;
  void forget(std::uint32_t neighbour_station_id) override;
  void reset() override;

 private:
  std::vector<std::unique_ptr<PoseEstimator>> estimators_;
  std::uint64_t samples_ = 0;
};

}  // namespace v2vlp::participants
