#pragma once
// A vehicle's motion over a short window, rebuilt from its beacons: compass headings and the
// displacement of the vehicle centre since the previous beacon (accelerometer / odometry).
//
// Compass readings carry white noise per beacon (0.5 deg by default) and a constant bias. The
// bias cancels in the heading *changes* the window needs; the white noise does not, so the
// headings are smoothed by a least-squares polynomial in time (a quadratic over about a second
// of driving is exact for constant yaw acceleration and averages the white noise down by
// ~sqrt(n)). What the smoothing leaves (the fit's coefficient uncertainty) is exposed, with the
// sensitivity of the relative poses to the coefficients, so that an estimator can carry it as
// nuisance states instead of treating the heading changes as exact.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp {

struct BeaconSample {
  double time_s = 0.0;
  double yaw = 0.0;  // measured (compass) yaw of the vehicle, radians CCW from east
  // Displacement of the vehicle centre since the previous beacon, in the body frame of the
  // previous beacon (x forward, y left) [m]. Ignored for the first beacon of a window.
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();
  // When finite: the displacement is in the body frame at this time instead, and the smoothed
  // heading there turns it. For pseudo-beacons between two of a vehicle's real beacons: their
  // odometry was turned into world axes by the earlier beacon's compass reading. Turned back by
  // that same reading, a step is the odometer's own again, in that beacon's frame; turned back
  // by the yaw interpolated at the previous pseudo-beacon, it would keep a share of two
  // readings' white noise, which no model carries (up to ~7 mm of path at 30 m/s).
  double displacement_frame_time_s = std::numeric_limits<double>::quiet_NaN();
};

class LocalTrajectory {
 public:
  struct Options {
    int heading_polynomial_degree = 2;  // 0 = mean heading, 1 = constant yaw rate, 2 = constant yaw acceleration
  };

  // Beacons must be sorted by time with distinct times (the caller's matcher guarantees it);
  // throws std::invalid_argument otherwise or when empty.
  LocalTrajectory(const std::vector<BeaconSample>& beacons, double reference_time_s);
  LocalTrajectory(const std::vector<BeaconSample>& beacons, double reference_time_s, const Options& options);

  double reference_time_s() const { return t_ref_; }
  double first_time_s() const { return times_.front(); }
  double last_time_s() const { return times_.back(); }
  // Smoothed measured yaw at time t (absolute: includes the compass bias).
  double smoothed_yaw(double t) const;
  // The pose at time t in the frame of the pose at the reference time (identity at t_ref).
  // Between beacons on the circular arc of constant speed and yaw rate that joins them;
  // outside the beacons, the nearest such arc extended.
  Pose2 relative_pose(double t) const;
  // RMS of the compass readings about the smoothing polynomial [rad]: the white noise seen.
  double heading_residual_rms() const { return residual_rms_; }
  int beacon_count() const { return static_cast<int>(times_.size()); }

  // Number of heading polynomial coefficients c_0..c_{terms-1} (powers of t - t_ref).
  int heading_terms() const { return static_cast<int>(coeffs_.size()); }
  // The smoothing polynomial's coefficients c_0.. (c_0 relative to an unwrap origin).
  const Eigen::VectorXd& heading_coefficients() const { return coeffs_; }
  // Covariance of the fitted coefficients when each compass reading carries white noise of
  // this standard deviation [rad]: sigma^2 (A^T A)^-1. c_0 is the smoothed heading at t_ref.
  Eigen::MatrixXd coefficient_covariance(double compass_white_sigma_rad) const;
  // d relative_pose(t) / d c_j for j = 1..terms-1 (c_0 rotates the whole window and leaves the
  // relative poses unchanged): rows x, y, yaw; one column per coefficient. The yaw row is exact
  // ((t - t_ref)^j); the position rows follow the integration of the displacements, linear
  // between beacons (the arc's own dependence on the heading change is second order).
  // At most three columns (degree <= 3), on the stack: an estimator asks at every reading time.
  using PoseJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3>;
  PoseJacobian relative_pose_jacobian(double t) const;
  // Both at once (the segment holding t is found once): what an estimator asks per instant.
  Pose2 relative_pose(double t, PoseJacobian* jacobian) const;

 private:
  // d position / d c_j, j = 1..3 (the columns past heading_terms() - 1 zero): of fixed size, so
  // that the per-beacon vector of them is filled without a run-time-size copy per beacon.
  using PositionJacobian = Eigen::Matrix<double, 2, 3>;
  // The arc joining beacons i and i+1, formed once: a query costs one sincos.
  struct Segment {
    Eigen::Matrix2d chord_rotation;  // chord direction (x axis along the chord)
    double length = 0.0, dpsi = 0.0;
    double inv_duration = 0.0;  // 1 / (t_{i+1} - t_i): a query's fraction of it without a division
    double half_sin = 0.0, half_cos = 0.0;  // sin, cos of dpsi / 2
  };
  double smoothed_offset(double t) const;  // smoothed yaw - yaw0_, unwrapped (the polynomial's value)
  std::size_t segment_index(double t) const;  // i of the segment [i, i+1] holding t (or nearest)
  Pose2 integrated_pose(double t) const { return integrated_pose(t, segment_index(t)); }  // in the frame of the first beacon's smoothed pose
  Pose2 integrated_pose(double t, std::size_t segment) const;
  PositionJacobian integrated_position_jacobian(double t) const { return integrated_position_jacobian(t, segment_index(t)); }
  PositionJacobian integrated_position_jacobian(double t, std::size_t segment) const;
  PoseJacobian relative_pose_jacobian(double t, std::size_t segment) const;
  double t_ref_;
  double yaw0_ = 0.0;                       // unwrap origin
  Eigen::VectorXd coeffs_;                  // smoothed yaw - yaw0_ as a polynomial of (t - t_ref)
  std::vector<double> times_;
  std::vector<Eigen::Vector2d> positions_;  // centre positions in the frame of the first beacon
  std::vector<double> yaws_;                // smoothed yaw - yaw0_ at each beacon
  std::vector<Segment> segments_;           // segments_[i] joins beacons i and i+1
  Pose2 ref_pose_;                          // integrated pose at t_ref
  Eigen::Matrix2d ref_rotation_t_;          // its R^T: the integrated frame -> the reference frame
  std::vector<PositionJacobian> position_jacobians_;  // d positions_ / d c_j, j >= 1
  std::vector<double> turn_times_;  // [i]: the time whose smoothed heading turns displacement i
  PositionJacobian ref_position_jacobian_;
  Eigen::MatrixXd unit_covariance_;         // (A^T A)^-1 in powers of (t - t_ref)
  double residual_rms_ = 0.0;
};

}  // namespace v2vlp
