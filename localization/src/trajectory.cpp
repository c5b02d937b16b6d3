#include "v2vlp/localization/trajectory.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "small_cholesky.hpp"

namespace v2vlp {
namespace {
// sin and cos of a / 2: by their series for |a| < 0.2 rad (the first terms left out are below
// 3e-17), else by sincos. A segment between beacons 10-50 ms apart turns by milliradians. Two
// terms longer than small_angle_sin_cos (3e-13): the heading is carried from segment to segment
// by these, a hundred of them per trajectory, where an estimator's per-instant queries and
// rotations take the shorter series (the longer one there costs 1 % of a tracked window update).
void half_angle(double a, double* s, double* c) {
  const double h = 0.5 * a;
  if (!(std::abs(h) < 0.1)) {
    *s = std::sin(h);
    *c = std::cos(h);
    return;
  }
  const double h2 = h * h;
  *s = h * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0 * (1.0 - h2 / 42.0 * (1.0 - h2 / 72.0))));
  *c = 1.0 - h2 / 2.0 * (1.0 - h2 / 12.0 * (1.0 - h2 / 30.0 * (1.0 - h2 / 56.0)));
}
}  // namespace

LocalTrajectory::LocalTrajectory(const std::vector<BeaconSample>& beacons, double reference_time_s)
    : LocalTrajectory(beacons, reference_time_s, Options{}) {}

LocalTrajectory::LocalTrajectory(const std::vector<BeaconSample>& beacons, double t_ref, const Options& options)
    : t_ref_(t_ref) {
  if (beacons.empty()) throw std::invalid_argument("LocalTrajectory: no beacons");
  if (options.heading_polynomial_degree < 0 || options.heading_polynomial_degree > 3)
    throw std::invalid_argument("LocalTrajectory::Options::heading_polynomial_degree must be in [0, 3]");
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const auto& b = beacons[i];
    if (!std::isfinite(b.time_s) || !std::isfinite(b.yaw) || !b.displacement.allFinite() ||
        std::isinf(b.displacement_frame_time_s))
      throw std::invalid_argument("LocalTrajectory: non-finite beacon");
    if (i > 0 && !(b.time_s > beacons[i - 1].time_s))
      throw std::invalid_argument("LocalTrajectory: beacons must have strictly increasing times");
  }
  const int n = static_cast<int>(beacons.size());
  // Unwrap the headings along the window (a vehicle does not turn by pi between beacons), into
  // yaws_ for now: the smoothed headings replace them below.
  yaw0_ = beacons.front().yaw;
  times_.resize(static_cast<std::size_t>(n));
  yaws_.resize(static_cast<std::size_t>(n));
  double prev = 0.0;
  for (int i = 0; i < n; ++i) {
    prev += i == 0 ? 0.0 : angle_diff(beacons[i - 1].yaw, beacons[i].yaw);
    yaws_[static_cast<std::size_t>(i)] = prev;
    times_[static_cast<std::size_t>(i)] = beacons[i].time_s;
  }
  // Least-squares polynomial of the heading in x = (t - t_ref) / scale, scaled to the window so
  // that the monomials on [-1, 0] stay well conditioned (the normal equations' condition number
  // is below 2e4 for a cubic over evenly spread beacons: 1e-12 of the coefficients, against a
  // compass noise of 1e-2 rad); never more terms than beacons. The normal equations are formed
  // directly, from the moments sum x^k (a service builds two trajectories from ~100
  // pseudo-beacons per window update), and their inverse is also the fit's unit covariance.
  const int terms = std::min(options.heading_polynomial_degree + 1, n);
  const double scale = std::max(1e-3, times_.back() - times_.front());
  const double inv_scale = 1.0 / scale;
  using Small = detail::SmallCholesky<4>::Mat;
  using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  double moments[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, aty_sums[4] = {0.0, 0.0, 0.0, 0.0};
  const int orders = 2 * terms - 1;
  for (int i = 0; i < n; ++i) {
    const double x = (times_[static_cast<std::size_t>(i)] - t_ref) * inv_scale;
    const double u = yaws_[static_cast<std::size_t>(i)];
    double p = 1.0;
    for (int k = 0; k < orders; ++k, p *= x) {
      moments[k] += p;
      if (k < terms) aty_sums[k] += u * p;
    }
  }
  Small ata(terms, terms);
  SmallVec aty(terms);
  for (int a = 0; a < terms; ++a) {
    aty[a] = aty_sums[a];
    for (int b = 0; b < terms; ++b) ata(a, b) = moments[a + b];
  }
  // Inverted by its Cholesky factor; a pivot below 1e-12 of the largest diagonal entry is
  // numerically singular (beacons bunched in time): then the pseudo-inverse, which drops the
  // terms the times cannot resolve.
  detail::SmallCholesky<4> chol;
  const Small ata_inv = chol.compute(ata, 1e-12 * ata.diagonal().maxCoeff())
                            ? chol.inverse()
                            : Small(ata.completeOrthogonalDecomposition().pseudoInverse());
  const SmallVec scaled = ata_inv * aty;
  // The smoothed headings at the beacons (less yaw0_, unwrapped: every use takes them modulo
  // 2 pi) and the residuals' RMS, in one pass.
  double rss = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = (times_[static_cast<std::size_t>(i)] - t_ref) * inv_scale;
    double y = 0.0;
    for (int j = terms - 1; j >= 0; --j) y = y * x + scaled[j];
    const double r = y - yaws_[static_cast<std::size_t>(i)];
    rss += r * r;
    yaws_[static_cast<std::size_t>(i)] = y;
  }
  if (n > terms) residual_rms_ = std::sqrt(rss / (n - terms));
  // Back to powers of (t - t_ref): c_j = c'_j / scale^j, and the covariance likewise.
  SmallVec unscale(terms);
  for (int j = 0; j < terms; ++j) unscale[j] = j == 0 ? 1.0 : unscale[j - 1] * inv_scale;
  coeffs_ = scaled.cwiseProduct(unscale);
  unit_covariance_ = unscale.asDiagonal() * ata_inv * unscale.asDiagonal();

  // Integrate the displacements with the smoothed headings. Each displacement turns by the
  // heading at its segment's start, carried from beacon to beacon by the segment's heading change
  // (its cosine and sine from the half angle's, which the arc needs anyway): one sincos in all,
  // not one per beacon; the rounding this accumulates is ~1e-16 rad per beacon.
  positions_.resize(n);
  positions_[0] = Eigen::Vector2d::Zero();
  segments_.resize(n > 1 ? n - 1 : 0);
  turn_times_.resize(n);
  turn_times_[0] = times_[0];
  double c = std::cos(yaws_[0]), sn = std::sin(yaws_[0]);
  // The displacements framed at one beacon's time come in runs (every pseudo-beacon of its
  // interval): one sincos a run.
  double frame_t = std::numeric_limits<double>::quiet_NaN(), frame_c = 1.0, frame_s = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    Segment& seg = segments_[i];
    seg.inv_duration = 1.0 / (times_[i + 1] - times_[i]);
    seg.dpsi = angle_diff(yaws_[i], yaws_[i + 1]);
    half_angle(seg.dpsi, &seg.half_sin, &seg.half_cos);
    // The displacement's frame: the segment's start, or the time it names.
    const BeaconSample& next = beacons[i + 1];
    double rc = c, rs = sn;
    turn_times_[i + 1] = times_[i];
    if (!std::isnan(next.displacement_frame_time_s)) {
      turn_times_[i + 1] = next.displacement_frame_time_s;
      if (!(next.displacement_frame_time_s == frame_t)) {
        frame_t = next.displacement_frame_time_s;
        const double a = smoothed_offset(frame_t);
        frame_c = std::cos(a);
        frame_s = std::sin(a);
      }
      rc = frame_c;
      rs = frame_s;
    }
    const Eigen::Vector2d& d = next.displacement;
    positions_[i + 1] = positions_[i] + Eigen::Vector2d(rc * d.x() - rs * d.y(), rs * d.x() + rc * d.y());
    const double cd = 1.0 - 2.0 * seg.half_sin * seg.half_sin, sd = 2.0 * seg.half_sin * seg.half_cos;
    const double c_next = c * cd - sn * sd;
    sn = sn * cd + c * sd;
    c = c_next;
    const Eigen::Vector2d chord = positions_[i + 1] - positions_[i];
    seg.length = chord.norm();
    // The rotation taking x onto the chord: its columns are the chord's direction and its normal.
    const Eigen::Vector2d along = seg.length > 0.0 ? Eigen::Vector2d(chord / seg.length) : Eigen::Vector2d::UnitX();
    seg.chord_rotation << along.x(), -along.y(), along.y(), along.x();
  }
  ref_pose_ = integrated_pose(t_ref);
  ref_rotation_t_ = ref_pose_.rotation().transpose();

  // Each displacement is rotated by the smoothed heading at the start of its segment (or at its
  // frame's time), whose derivative with respect to c_j is (t - t_ref)^j: the rotated
  // displacement turns by it.
  const int nj = terms - 1;
  position_jacobians_.resize(n);
  position_jacobians_[0].setZero();
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector2d step = positions_[i] - positions_[i - 1];
    const Eigen::Vector2d turned(-step.y(), step.x());
    const double tau = turn_times_[i] - t_ref;
    PositionJacobian& jac = position_jacobians_[i];
    jac = position_jacobians_[i - 1];
    double p = tau;
    for (int j = 0; j < nj; ++j, p *= tau) jac.col(j) += turned * p;
  }
  ref_position_jacobian_ = integrated_position_jacobian(t_ref);
}

Eigen::MatrixXd LocalTrajectory::coefficient_covariance(double sigma) const {
  return sigma * sigma * unit_covariance_;
}

std::size_t LocalTrajectory::segment_index(double t) const {
  const std::size_t n = times_.size();
  if (n < 2) return 0;  // one beacon: no segment (the callers return that beacon's pose)
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  return std::clamp<std::size_t>(i, 1, n - 1) - 1;
}

LocalTrajectory::PositionJacobian LocalTrajectory::integrated_position_jacobian(double t, std::size_t i) const {
  if (times_.size() == 1) return position_jacobians_[0];
  const double f = (t - times_[i]) * segments_[i].inv_duration;
  return (1.0 - f) * position_jacobians_[i] + f * position_jacobians_[i + 1];
}

LocalTrajectory::PoseJacobian LocalTrajectory::relative_pose_jacobian(double t) const {
  return relative_pose_jacobian(t, segment_index(t));
}

LocalTrajectory::PoseJacobian LocalTrajectory::relative_pose_jacobian(double t, std::size_t segment) const {
  const int nj = heading_terms() - 1;
  PoseJacobian jac(3, nj);
  // relative position = R(-yaw_ref) (P(t) - P(t_ref)); yaw_ref does not depend on c_j, j >= 1.
  jac.topRows<2>() = (ref_rotation_t_ * (integrated_position_jacobian(t, segment) - ref_position_jacobian_)).leftCols(nj);
  const double tau = t - t_ref_;
  double p = tau;
  for (int j = 0; j < nj; ++j, p *= tau) jac(2, j) = p;
  return jac;
}

double LocalTrajectory::smoothed_offset(double t) const {
  const double x = t - t_ref_;
  double y = 0.0;
  for (int j = static_cast<int>(coeffs_.size()) - 1; j >= 0; --j) y = y * x + coeffs_[j];
  return y;
}

double LocalTrajectory::smoothed_yaw(double t) const { return wrap_pi(yaw0_ + smoothed_offset(t)); }

// i: the segment [i, i+1] containing t, or the first / last one for extrapolation (segment_index).
Pose2 LocalTrajectory::integrated_pose(double t, std::size_t i) const {
  Pose2 p;
  const std::size_t n = times_.size();
  if (n == 1) {
    p.position = positions_[0];
    p.yaw = yaws_[0];
    return p;
  }
  if (t == times_[i] || t == times_[i + 1]) {  // at a beacon (every reading of the localization service)
    const std::size_t b = t == times_[i] ? i : i + 1;
    p.position = positions_[b];
    p.yaw = yaws_[b];
    return p;
  }
  p.yaw = smoothed_offset(t);  // unwrapped like yaws_ (the callers wrap what they return)
  const double f = (t - times_[i]) * segments_[i].inv_duration;
  // Constant speed and yaw rate over the segment: the centre moves on a circular arc that turns
  // by the heading change dpsi and ends at the measured displacement (the chord). In the chord's
  // frame the point at fraction f is L / (2 sin(dpsi/2)) (sin(dpsi (f - 1/2)) + sin(dpsi/2),
  // cos(dpsi/2) - cos(dpsi (f - 1/2))); a straight segment is its dpsi -> 0 limit.
  const Segment& seg = segments_[i];
  const double len = seg.length, dpsi = seg.dpsi;
  Eigen::Vector2d local;
  if (std::abs(dpsi) < 1e-6) {
    local = Eigen::Vector2d(len * f, 0.5 * len * dpsi * f * (1.0 - f));  // second-order series
  } else {
    const double g = len / (2.0 * seg.half_sin);
    const double u = dpsi * (f - 0.5);  // at most half a segment's heading change: small
    double sin_u, cos_u;
    small_angle_sin_cos(u, &sin_u, &cos_u);
    local = Eigen::Vector2d(g * (sin_u + seg.half_sin), g * (seg.half_cos - cos_u));
  }
  p.position = positions_[i] + seg.chord_rotation * local;
  return p;
}

Pose2 LocalTrajectory::relative_pose(double t, PoseJacobian* jacobian) const {
  const std::size_t segment = segment_index(t);
  if (jacobian) *jacobian = relative_pose_jacobian(t, segment);
  const Pose2 p = integrated_pose(t, segment);
  Pose2 r;
  r.position = ref_rotation_t_ * (p.position - ref_pose_.position);
  r.yaw = wrap_pi(p.yaw - ref_pose_.yaw);
  return r;
}

Pose2 LocalTrajectory::relative_pose(double t) const { return relative_pose(t, nullptr); }

}  // namespace v2vlp
