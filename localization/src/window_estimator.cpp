#include "v2vlp/localization/window_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "v2vlp/localization/angles.hpp"
#include "small_cholesky.hpp"

namespace v2vlp {

const char* to_string(WindowEstimator::Status status) {
  switch (status) {
    case WindowEstimator::Status::ok: return "ok";
    case WindowEstimator::Status::ambiguous: return "ambiguous";
    case WindowEstimator::Status::not_converged: return "not_converged";
    case WindowEstimator::Status::degenerate: return "degenerate";
    case WindowEstimator::Status::no_observations: return "no_observations";
  }
  return "?";
}

// One reading with everything the model needs that does not depend on the unknown state.
struct WindowEstimator::Prepared {
  static constexpr int kMaxNuisance = 3;  // heading polynomial of degree <= 3: c_1..c_3 per vehicle
  static constexpr int kMaxOdometryModes = 4;
  static constexpr int kMaxDim = 3 + 2 * kMaxNuisance + 2 * kMaxOdometryModes;
  // The ego's and the neighbour's motion at one reading instant t_k, shared by its readings.
  struct Instant {
    double time_s;                  // t_k
    Eigen::Matrix2d ego_rot_t;      // R(-eps_k): ego reference frame -> ego frame at t_k
    Eigen::Vector2d ego_pos;        // ego centre at t_k in the ego reference frame
    double ego_yaw;                 // eps_k
    // Sensitivity to the nuisance states (heading coefficients c_1.. of each vehicle): of the ego
    // centre and yaw at t_k, and of the neighbour's centre and yaw in its reference-time frame.
    Eigen::Matrix<double, 2, kMaxNuisance> ego_pos_jac;
    Eigen::Matrix<double, 1, kMaxNuisance> ego_yaw_jac;
    Eigen::Matrix<double, 2, kMaxNuisance> nb_pos_jac;
    Eigen::Matrix<double, 1, kMaxNuisance> nb_yaw_jac;
    // The odometry walk at t_k: sum over modes j of odometry_basis[j] * (state pair j), in the
    // ego's reference axes; odometry_remainder is the variance per axis the modes leave [m^2].
    Eigen::Matrix<double, 1, kMaxOdometryModes> odometry_basis;
    double odometry_remainder;
  };
  // One reading with everything the model needs that does not depend on the unknown state.
  struct Row {
    int instant;                    // index into instants
    Eigen::Vector2d led_in_nb_ref;  // LED position in the neighbour's reference-time body frame
    double led_yaw_in_nb_ref;       // LED boresight yaw in that frame
    Eigen::Vector2d led_dir_in_nb_ref;  // unit boresight of the LED in that frame
    Eigen::Vector2d swing;          // d LED position / d neighbour yaw (its mount turned a quarter)
    Eigen::Vector2d pd_mount;
    double pd_yaw;
    Eigen::Vector2d pd_dir;             // unit boresight of the photodiode, ego body frame
    double k, m, n, fov, cos_fov;
    double z, sigma;
    double sigma_reading;  // the receiver noise alone; sigma adds the odometry remainder to it
    // A merged row (Options::merge_readings_s) is predicted as the mean of the model at two
    // instants t_m -+ s (t_m and s^2 the mean and variance of its readings' times): exact for a
    // light that changes quadratically in time, where the model at t_m alone errs by
    // h''(t_m) s^2 / 2. The fields above are the first point's; twin_instant < 0: one point.
    int twin_instant = -1;
    Eigen::Vector2d twin_led_in_nb_ref, twin_led_dir_in_nb_ref, twin_swing;
  };
  std::vector<Instant> instants;
  // An instant's motion with the nuisance states applied, at the state of one evaluation.
  struct InstantState {
    Eigen::Matrix2d r_eps;     // ego reference frame -> ego frame at t_k (corrected)
    Eigen::Vector2d base;      // ego centre at t_k less the odometry walk, reference axes
    Eigen::Matrix2d r_both;    // r_eps R(psi): the neighbour's reference frame -> ego frame at t_k
    Eigen::Matrix2d led_turn;  // r_both R(neighbour yaw correction): LED boresights into the ego frame at t_k
    Eigen::Vector2d nb_shift;  // the neighbour centre's correction, its reference frame
    double nb_dyaw;            // the neighbour yaw's correction
  };
  std::vector<Row> rows;
  int readings = 0;    // the readings the rows stand for (several per row when merged)
  // Merged rows (Options::merge_readings_s) keep the chi-square a statistic of the readings:
  // inside each bucket, the readings' deviations from their mean, slope and curvature in time
  // (orthogonal polynomials of their times) are noise alone whatever the state. within_chi2 is
  // their sum of squares over one reading's variance, the shares of the slope and curvature
  // imputed (merge_readings), and within_dof its degrees of freedom: a bucket of five keeps its
  // five. A model error of delta sigmas per reading then raises chi2 / dof by ~delta^2 and a
  // misweighted noise by its factor squared, as without merging (the merged rows alone would show
  // the first five times as strongly), and so does a prior's residual.
  double within_chi2 = 0.0;
  int within_dof = 0;
  // A usable reading (or the mean of several: Options::merge_readings_s) and its pair's constants.
  struct Reading {
    double time_s, rss_w;
    double time_spread_s;  // standard deviation of the merged readings' times (0: one reading)
    int count;
    int pair;  // index into prepare()'s pair constants (its emitter and detector among them)
    // Merged: sum of the squared deviations of the readings from their mean (beyond their
    // slope and curvature in time, whose shares are imputed) [W^2] and its degrees of freedom.
    double scatter_w2 = 0.0;
    int scatter_dof = 0;
  };
  std::vector<Reading> usable;  // prepare()'s buffer
  // merge_readings()'s buffers: the buckets open, one per pair, and its output (swapped with usable).
  struct OpenBucket {
    int pair;
    double bucket;  // floor((t_ref - t) / bucket_s), as a double: any finite time is valid input
    double dt_sum, rss_sum;  // times relative to the first reading's
    int count;
    std::size_t first, last;  // the bucket's readings lie in [first, last] of usable
  };
  std::vector<OpenBucket> open_buckets;
  std::vector<Reading> merged;
  struct NeighbourPose {
    Pose2 pose;
    Eigen::Matrix2d rotation;
  };
  std::vector<NeighbourPose> nb_poses;  // prepare()'s: the neighbour's pose at each instant
  int ne = 0, nn = 0;  // nuisance states of the ego and of the neighbour
  int no = 0;          // odometry modes (two states each)
  bool odometry_remainder = false;  // some row's noise takes a remainder of the walk
  // The walk's span T back from t_ref [s] and its modes' scale sqrt(2 rate T) [m] (no > 0).
  double odometry_span_s = 0.0, odometry_scale_m = 0.0;
  int odometry_offset() const { return 3 + ne + nn; }
  int dim() const { return 3 + ne + nn + 2 * no; }
  bool has_prior = false;  // a prior on the relative heading
  double prior_mean = 0.0;
  double prior_sigma = std::numeric_limits<double>::infinity();  // heading marginal, all parts
  // Prior on the state block [prior_offset, dim): heading (with has_prior) and the nuisance
  // states. Residual = prior_sqrt_info * (state block - mean); mean (prior_mean, 0, ..., 0).
  int prior_offset = 3;
  using PriorMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  PriorMat prior_sqrt_info;
  PriorMat prior_info;           // prior_sqrt_info^T prior_sqrt_info, formed once per call
  PriorMat nuisance_prior_info;  // the nuisance states' marginal prior information (no heading prior)
  int prior_rows() const { return static_cast<int>(prior_sqrt_info.rows()); }
  // The weighted Jacobian and residuals of one linearisation (rows x dim), kept for the call:
  // J^T J from its columns (gram) is several times faster than a rank update per reading.
  mutable Eigen::MatrixXd jacobian;
  mutable Eigen::VectorXd residuals;
  mutable Eigen::VectorXd huber_scale;
  mutable std::vector<InstantState> instant_states;  // one evaluation's (StateTrig)
  // The full state the fast path converged to when its fit was poor (TrackOutcome::poor_fit).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1> tracked_minimum;
  void reset();  // as default-constructed, the buffers' capacity kept
};

namespace {
// The relative pose at t_prev carried to t_ref by e and n, the ego's and the neighbour's poses at
// t_prev in their frames at t_ref; and back.
RelativeState carry_by(const RelativeState& at_prev, const Pose2& e, const Pose2& n) {
  const Eigen::Vector2d position = e.to_world(at_prev.position);  // neighbour at t_prev, ego frame at t_ref
  RelativeState s;
  s.heading = wrap_pi(e.yaw + at_prev.heading - n.yaw);
  s.position = position - Pose2{Eigen::Vector2d::Zero(), s.heading}.to_world(n.position);
  return s;
}
RelativeState carry_back_by(const RelativeState& at_ref, const Pose2& e, const Pose2& n) {
  RelativeState s;
  s.heading = wrap_pi(at_ref.heading - e.yaw + n.yaw);
  s.position = e.to_body(at_ref.position + Pose2{Eigen::Vector2d::Zero(), at_ref.heading}.to_world(n.position));
  return s;
}
}  // namespace

RelativeState carry_relative_state(const RelativeState& at_prev, double t_prev, const LocalTrajectory& ego,
                                   const LocalTrajectory& neighbour) {
  return carry_by(at_prev, ego.relative_pose(t_prev), neighbour.relative_pose(t_prev));
}

namespace {

constexpr double kHalfPi = kPi / 2;
using StateVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, WindowEstimator::Prepared::kMaxDim, 1>;
using GradRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, WindowEstimator::Prepared::kMaxDim>;
// Normal equations of run-time size on the stack: a window update allocates nothing per iteration.
using NormalMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, WindowEstimator::Prepared::kMaxDim,
                                WindowEstimator::Prepared::kMaxDim>;

// The normal equations' Cholesky factor (small_cholesky.hpp).
using Cholesky = detail::SmallCholesky<WindowEstimator::Prepared::kMaxDim>;

// J^T J of the weighted Jacobian (rows: readings, column-major) as the dot products of its
// columns, each pair once: with a few columns and a few hundred rows this takes a third of the
// instructions of Eigen's blocked rank update, whose packing pays off only for larger matrices.
NormalMat gram(const Eigen::MatrixXd& jac) {
  const Eigen::Index n = jac.cols();
  NormalMat h(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b <= a; ++b) h(a, b) = h(b, a) = jac.col(a).dot(jac.col(b));
  return h;
}

Eigen::Matrix2d rot(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }  // J v: a quarter turn

// Rotation by a small angle (the nuisance states turn headings by well under a degree).
Eigen::Matrix2d small_rot(double a) {
  double s, c;
  small_angle_sin_cos(a, &s, &c);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

// What one evaluation shares between readings: the state's rotation, and each instant's motion
// with the nuisance states applied (two small rotations per instant, not per reading). Fills the
// Prepared's scratch: one StateTrig per Prepared at a time.
struct StateTrig {
  using Prepared = WindowEstimator::Prepared;
  StateVec x;
  Eigen::Matrix2d r_psi;
  int ne = 0, nn = 0, no = 0;
  const std::vector<Prepared::InstantState>* at;
  // with_nuisance false: the pose alone (x holds x, y, heading; the nuisance states at zero).
  StateTrig(const StateVec& s, const Prepared& p, bool with_nuisance = true)
      : x(s), r_psi(rot(s[2])), ne(with_nuisance ? p.ne : 0), nn(with_nuisance ? p.nn : 0),
        no(with_nuisance ? p.no : 0), at(&p.instant_states) {
    auto& states = p.instant_states;
    states.resize(p.instants.size());
    const int o = 3 + ne, oo = 3 + ne + nn;
    // The blocks of run-time size (ne, nn, no <= 4) as scalar loops into fixed-size vectors:
    // Eigen's run-time-size products of them cost about twice these loops.
    const double* xs = x.data();
    for (std::size_t k = 0; k < p.instants.size(); ++k) {
      const Prepared::Instant& in = p.instants[k];
      Prepared::InstantState& is = states[k];
      double bx = in.ego_pos.x(), by = in.ego_pos.y();
      if (ne > 0) {
        double turn = 0.0;
        for (int j = 0; j < ne; ++j) {
          const double c = xs[3 + j];
          bx += in.ego_pos_jac(0, j) * c;
          by += in.ego_pos_jac(1, j) * c;
          turn += in.ego_yaw_jac[j] * c;
        }
        is.r_eps.noalias() = small_rot(-turn) * in.ego_rot_t;
      } else {
        is.r_eps = in.ego_rot_t;
      }
      for (int j = 0; j < no; ++j) {
        const double w = in.odometry_basis[j];
        bx -= w * xs[oo + 2 * j];
        by -= w * xs[oo + 2 * j + 1];
      }
      is.base = Eigen::Vector2d(bx, by);
      is.r_both.noalias() = is.r_eps * r_psi;
      if (nn > 0) {
        double sx = 0.0, sy = 0.0, dyaw = 0.0;
        for (int j = 0; j < nn; ++j) {
          const double c = xs[o + j];
          sx += in.nb_pos_jac(0, j) * c;
          sy += in.nb_pos_jac(1, j) * c;
          dyaw += in.nb_yaw_jac[j] * c;
        }
        is.nb_dyaw = dyaw;
        is.nb_shift = Eigen::Vector2d(sx, sy);
        is.led_turn.noalias() = is.r_both * small_rot(dyaw);
      } else {
        is.nb_dyaw = 0.0;
        is.nb_shift.setZero();
        is.led_turn = is.r_both;
      }
    }
  }
};

// Predicted reading of one row at a state, and optionally its gradient. Angles are handled as
// dot and cross products (cos and sin of phi and theta) so that a reading costs one exp and one
// log and no other transcendental. Outside the admissible angles the model gives the noise offset N and a
// zero gradient.
// One point of a row: its instant and the LED's geometry there.
struct RowPoint {
  int instant;
  const Eigen::Vector2d& led_in_nb_ref;
  const Eigen::Vector2d& led_dir_in_nb_ref;
  const Eigen::Vector2d& swing;
};

// Inlined into predict_row: a call per reading costs ~2 % of a window update.
[[gnu::always_inline]] inline double predict_point(const WindowEstimator::Prepared& p,
                                                   const WindowEstimator::Prepared::Row& r, const RowPoint& pt,
                                                   const StateTrig& st, GradRow* grad) {
  const auto& is = (*st.at)[static_cast<std::size_t>(pt.instant)];
  const Eigen::Vector2d led_pos = pt.led_in_nb_ref + is.nb_shift + pt.swing * is.nb_dyaw;
  const Eigen::Vector2d led_rot = st.r_psi * led_pos;
  const Eigen::Vector2d u = st.x.head<2>() + led_rot - is.base;  // ego centre at t_k -> LED, reference axes
  const Eigen::Vector2d v = is.r_eps * u - r.pd_mount;            // PD -> LED at t_k
  const Eigen::Vector2d led_dir = is.led_turn * pt.led_dir_in_nb_ref;
  const double d2 = v.squaredNorm();
  if (!(d2 > 0.0)) {
    if (grad) grad->setZero(st.x.size());
    return r.n;
  }
  // Reciprocals once: a division costs several multiplications' time, and a point took a dozen.
  const double inv_d2 = 1.0 / d2, inv_d = std::sqrt(inv_d2);
  // theta: from the photodiode's boresight to v; phi: from the LED's boresight to -v. Their
  // cosines times d, then the cosines.
  const double cos_th_d = r.pd_dir.dot(v), cos_ph_d = -led_dir.dot(v);
  const double c_th = cos_th_d * inv_d, c_ph = cos_ph_d * inv_d;
  if (!(c_ph > 0.0) || !(c_th > r.cos_fov)) {
    if (grad) grad->setZero(st.x.size());
    return r.n;
  }
  // exp(m ln c) rather than pow: a quarter fewer instructions (1-2 % of a window update), and
  // within ~1e-15 relative for the orders and angles here (c_ph in (0, 1]).
  const double q = r.k * std::exp(r.m * std::log(c_ph)) * c_th * inv_d2;
  if (grad) {
    grad->resize(st.x.size());
    const auto& in = p.instants[static_cast<std::size_t>(pt.instant)];
    // d ln q / d bearing = -m tan(phi) - tan(theta); d ln q / d led_yaw = m tan(phi);
    // d ln q / d v (through the range) = -2 v / d^2; d bearing / d v = (-v_y, v_x) / d^2.
    // tan = sin / cos with the 1 / d of both cancelled (the cross product over the dot product),
    // both over one division.
    const double inv_both = 1.0 / (cos_ph_d * cos_th_d);
    const double tp = (led_dir.y() * v.x() - led_dir.x() * v.y()) * cos_th_d * inv_both;
    const double tt = (r.pd_dir.x() * v.y() - r.pd_dir.y() * v.x()) * cos_ph_d * inv_both;
    const Eigen::Vector2d dbearing(-v.y() * inv_d2, v.x() * inv_d2);
    const Eigen::RowVector2d dq_dv = q * ((-r.m * tp - tt) * dbearing - (2.0 * inv_d2) * v).transpose();
    const double dq_dled_yaw = q * r.m * tp;  // the LED's boresight in the ego frame at t_k
    const Eigen::RowVector2d dq_du = dq_dv * is.r_eps;
    grad->head<2>() = dq_du;
    (*grad)[2] = dq_dv * (is.r_eps * perp(led_rot)) + dq_dled_yaw;
    // Ego nuisance: moves the ego centre and turns the ego frame at t_k (d R(-eps) u / d eps = -J R(-eps) u).
    if (st.ne > 0) {
      const double turn = -dq_dv.dot(perp(is.r_eps * u)) - dq_dled_yaw;
      for (int j = 0; j < st.ne; ++j) (*grad)[3 + j] = turn * in.ego_yaw_jac[j] - dq_du.dot(in.ego_pos_jac.col(j));
    }
    // Neighbour nuisance: moves and turns its centre, which moves the LED (with its mount's swing)
    // and turns its boresight.
    if (st.nn > 0) {
      const Eigen::RowVector2d dq_dled = dq_dv * is.r_both;
      const double turn = dq_dled.dot(pt.swing) + dq_dled_yaw;
      for (int j = 0; j < st.nn; ++j)
        (*grad)[3 + st.ne + j] = dq_dled.dot(in.nb_pos_jac.col(j)) + turn * in.nb_yaw_jac[j];
    }
    // Odometry modes: shift u like the position does.
    const int oo = 3 + st.ne + st.nn;
    for (int j = 0; j < st.no; ++j) grad->segment<2>(oo + 2 * j) = dq_du * in.odometry_basis[j];
  }
  return q + r.n;
}

double predict_row(const WindowEstimator::Prepared& p, const WindowEstimator::Prepared::Row& r, const StateTrig& st,
                   GradRow* grad) {
  const double first = predict_point(p, r, {r.instant, r.led_in_nb_ref, r.led_dir_in_nb_ref, r.swing}, st, grad);
  if (r.twin_instant < 0) return first;
  GradRow twin_grad;
  const double second = predict_point(p, r, {r.twin_instant, r.twin_led_in_nb_ref, r.twin_led_dir_in_nb_ref, r.twin_swing},
                                      st, grad ? &twin_grad : nullptr);
  if (grad) *grad = 0.5 * (*grad + twin_grad);
  return 0.5 * (first + second);
}

// What the odometry modes leave of the walk at a row's time [m^2 per axis]; a merged row's, at
// the mean of its two points.
double row_remainder(const WindowEstimator::Prepared& p, const WindowEstimator::Prepared::Row& r) {
  const double first = p.instants[static_cast<std::size_t>(r.instant)].odometry_remainder;
  if (r.twin_instant < 0) return first;
  return 0.5 * (first + p.instants[static_cast<std::size_t>(r.twin_instant)].odometry_remainder);
}

// A row's noise with what the odometry modes leave of the walk (row_remainder, per axis [m^2]):
// the receiver's, and that variance times the squared gradient of the reading with respect to
// the position (grad: the row's gradient at the state of the evaluation).
double row_sigma_with_remainder(const WindowEstimator::Prepared::Row& r, double remainder, const GradRow& grad) {
  return std::sqrt(r.sigma_reading * r.sigma_reading + remainder * grad.head<2>().squaredNorm());
}

// The prior's residuals at a state (heading wrapped).
StateVec prior_residuals(const WindowEstimator::Prepared& p, const StateVec& x) {
  StateVec e = x.segment(p.prior_offset, p.dim() - p.prior_offset);
  if (p.has_prior) e[0] = wrap_pi(e[0] - p.prior_mean);
  return p.prior_sqrt_info * e;
}

// Huber: rho(r) = r^2/2 (|r| <= k), k|r| - k^2/2 beyond. As a residual for least squares:
// sign(r) sqrt(2 rho), whose derivative is `scale` times r's.
void robust(double r, double k, double* out, double* scale) {
  const double a = std::abs(r);
  if (a <= k) {
    *out = r;
    *scale = 1.0;
  } else {
    const double t = std::sqrt(2.0 * k * a - k * k);
    *out = std::copysign(t, r);
    *scale = k / t;
  }
}

// The pose-only fit's relative step and cost tolerances (fit_pose): 1 nm at 10 m when
// it is the answer; 1 um when the full state's refinement follows, which stops at 1 um itself
// (refine_with_nuisance).
constexpr double kPoseTol = 1e-10, kPoseTolWithNuisance = 1e-7;

// The pose-only fit (x, y, heading; the nuisance states at zero) with the heading prior's
// marginal: normalised readings through the Huber loss, and the prior. The nuisance states join
// afterwards (refine_with_nuisance): they are small, nearly linear and well constrained by their
// prior. Levenberg-Marquardt on the 3 x 3 normal equations, damped as refine_with_nuisance is
// (Nielsen's rule): Eigen's LM (MINPACK's lmder: a pivoted QR of the rows' Jacobian and the
// trust region's Levenberg parameter per step, every norm a stable norm) spent as many
// instructions on its own steps as on the rows it fitted.
struct PoseLinearisation {
  double cost = 0.0;  // sum of the squared robust residuals and the prior's
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();  // J^T J
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // J^T r
};

void linearise_pose(const WindowEstimator::Prepared& p, const Eigen::Vector3d& pose, double huber,
                    PoseLinearisation* out) {
  StateVec x(3);
  x = pose;
  const StateTrig st(x, p, false);
  GradRow g;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double c = 0.0;
  for (const auto& r : p.rows) {
    double f, s;
    robust((predict_row(p, r, st, &g) - r.z) / r.sigma, huber, &f, &s);
    const double w = s / r.sigma;
    const double j0 = g[0] * w, j1 = g[1] * w, j2 = g[2] * w;
    // The lower triangle by hand: Eigen's rank update of a 3-vector costs several times these.
    h(0, 0) += j0 * j0;
    h(1, 0) += j1 * j0;
    h(2, 0) += j2 * j0;
    h(1, 1) += j1 * j1;
    h(2, 1) += j2 * j1;
    h(2, 2) += j2 * j2;
    b += Eigen::Vector3d(j0, j1, j2) * f;
    c += f * f;
  }
  if (p.has_prior) {
    const double e = wrap_pi(pose[2] - p.prior_mean) / p.prior_sigma, w = 1.0 / p.prior_sigma;
    h(2, 2) += w * w;
    b[2] += w * e;
    c += e * e;
  }
  out->h = h.selfadjointView<Eigen::Lower>();
  out->b = b;
  out->cost = c;
}

struct PoseFit {
  Eigen::Vector3d pose;
  double cost;           // sqrt of the robust cost at pose
  Eigen::Matrix3d info;  // J^T J there (robust rows and the heading prior)
  bool converged;        // false: stopped at the evaluation limit
  bool merged = false;   // stopped early inside a known basin (stop_early)
};

// From `start`. Where the fit is the answer (converged_sigmas 0: no nuisance states), convergence
// is judged at each point reached by the Gauss-Newton step there (h delta = -b), not by the
// damped step just taken (short after a rejection, however far the minimum): it has converged
// when that step is below tol relative to the pose's size (|x| in metres, at least 1: 1e-10 is
// 1 nm at 10 m) or would lower the cost by less than tol of itself. That last step is taken
// without a new evaluation: near the minimum Gauss-Newton leaves about its square, and the cost
// and information at its start are the minimum's to that order. Where the full-state refinement
// follows (converged_sigmas > 0), from wherever this stops, the step just taken is judged
// instead, which saves the last evaluations: a step of converged_sigmas in the fit's own
// standard deviations, one that gained less than tol of the cost, or a damped step below tol
// ends it. It also stops where no reading depends on the position (no light predicted at the
// start: nothing to fit), and where no damped step lowers the cost (a kink at a field-of-view
// edge). stop_early, asked after each step taken, ends it inside a basin already fitted.
template <typename StopEarly>
PoseFit fit_pose(const WindowEstimator::Prepared& p, const Eigen::Vector3d& start, double huber, double tol,
                 double converged_sigmas, int max_evaluations, int* evaluations, const StopEarly& stop_early) {
  constexpr double kMinDamping = 1e-12, kMaxDamping = 1e12;
  PoseFit fit{start, 0.0, Eigen::Matrix3d::Zero(), true};
  PoseLinearisation at, trial_at;
  linearise_pose(p, fit.pose, huber, &at);
  int used = 1;
  double damping = 1e-3, growth = 2.0;
  const bool dark = !(at.h(0, 0) > 0.0) && !(at.h(1, 1) > 0.0);  // everywhere near the start
  bool judged = false;  // the current point's Gauss-Newton step was judged (it moves only when a step is taken)
  const bool refined_after = converged_sigmas > 0.0;
  while (!dark) {
    if (!judged && !refined_after) {
      judged = true;
      const Eigen::LLT<Eigen::Matrix3d> gn(at.h);
      if (gn.info() == Eigen::Success) {
        const Eigen::Vector3d step = -gn.solve(at.b);
        const double gain = -at.b.dot(step);  // |step|_h^2, what the linear model gains (twice)
        if (step.allFinite() &&
            (step.lpNorm<Eigen::Infinity>() <= tol * std::max(1.0, fit.pose.head<2>().norm()) || gain <= tol * at.cost)) {
          fit.pose += step;
          break;
        }
      }
    }
    if (used >= max_evaluations) {
      fit.converged = false;
      break;
    }
    if (!(damping <= kMaxDamping)) break;  // no step lowers the cost
    Eigen::Matrix3d a = at.h;
    a.diagonal() += damping * at.h.diagonal().cwiseMax(1e-12 * at.h.diagonal().maxCoeff());
    const Eigen::LLT<Eigen::Matrix3d> llt(a);
    const Eigen::Vector3d delta = llt.info() == Eigen::Success ? Eigen::Vector3d(-llt.solve(at.b))
                                                                : Eigen::Vector3d::Constant(std::nan(""));
    if (!delta.allFinite()) {
      damping *= 10.0;
      continue;
    }
    if (refined_after && delta.lpNorm<Eigen::Infinity>() <= tol * std::max(1.0, fit.pose.head<2>().norm())) {
      fit.pose += delta;
      break;
    }
    const double h_step = delta.dot(at.h * delta);
    linearise_pose(p, fit.pose + delta, huber, &trial_at);
    ++used;
    if (trial_at.cost < at.cost) {
      const double predicted = -(2.0 * at.b.dot(delta) + h_step);
      const double rho = predicted > 0.0 ? (at.cost - trial_at.cost) / predicted : 0.0;
      const double decrease = at.cost - trial_at.cost;
      damping = std::max(kMinDamping, damping * std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      growth = 2.0;
      fit.pose += delta;
      std::swap(at, trial_at);
      judged = false;
      if (refined_after && (decrease <= tol * at.cost || std::sqrt(std::max(0.0, h_step)) <= converged_sigmas)) break;
      if (stop_early(fit.pose)) {
        fit.merged = true;
        break;
      }
    } else {
      damping *= growth;
      growth *= 2.0;
    }
  }
  *evaluations += used;
  fit.cost = std::sqrt(at.cost);
  fit.info = at.h;
  return fit;
}

// Robust cost (sum of 2 rho over the rows, plus the prior's squares) at a full state; with
// `within`, plus what merged rows leave of their readings (Prepared::within_chi2): with an
// infinite huber, the readings' chi-square. pose_only: x's nuisance states are zero, and the
// instants' motion is taken as it is (the same cost, without applying them).
double robust_cost(const WindowEstimator::Prepared& p, const StateVec& x, double huber, bool within = false,
                   bool pose_only = false) {
  const StateTrig st(x, p, !pose_only);
  double c = 0.0;
  for (const auto& r : p.rows) {
    double out, s;
    robust((predict_row(p, r, st, nullptr) - r.z) / r.sigma, huber, &out, &s);
    c += out * out;
  }
  if (p.prior_rows() > 0) c += prior_residuals(p, x).squaredNorm();
  return within ? c + p.within_chi2 : c;
}

// Adds the prior's information and gradient to normal equations of the full state at x;
// returns its chi-square (0 without a prior).
double add_prior(const WindowEstimator::Prepared& p, const StateVec& x, NormalMat* h, StateVec* b) {
  if (p.prior_rows() == 0) return 0.0;
  const int k = p.dim() - p.prior_offset;
  const StateVec e = prior_residuals(p, x);
  h->bottomRightCorner(k, k) += p.prior_info;
  b->tail(k) += p.prior_sqrt_info.transpose() * e;
  return e.squaredNorm();
}

// The robust residuals linearised at a full state: their cost, and the normal equations
// J^T J, J^T r (prior included).
struct Linearisation {
  double cost = 0.0;
  NormalMat h;
  StateVec b;
};

void linearise(const WindowEstimator::Prepared& p, const StateVec& x, double huber, Linearisation* out) {
  const int n = p.dim();
  const auto m = static_cast<Eigen::Index>(p.rows.size());
  Eigen::MatrixXd& jac = p.jacobian;
  Eigen::VectorXd& res = p.residuals;
  jac.resize(m, n);
  res.resize(m);
  double c = 0.0;
  const StateTrig st(x, p);
  GradRow g;
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& r = p.rows[static_cast<std::size_t>(i)];
    double s;
    robust((predict_row(p, r, st, &g) - r.z) / r.sigma, huber, &res[i], &s);
    c += res[i] * res[i];
    jac.row(i) = g * (s / r.sigma);
  }
  out->h = gram(jac);
  out->b.noalias() = jac.transpose() * res;
  c += add_prior(p, x, &out->h, &out->b);
  out->cost = c;
}

// Levenberg-Marquardt on the full state (pose and nuisance) from a pose fit or a start, on the
// normal equations of the robust residuals. Damped, because one photodiode behind a car in a
// queue leaves a long curved valley (lateral offset against relative heading, bent by the
// heading polynomials' states): undamped Gauss-Newton steps overshoot along it, and halving
// them stalls short of the minimum. A trial is linearised as it is evaluated: most are taken,
// and their normal equations are the next iteration's. The damping follows Nielsen's rule (the
// gain ratio of the step taken sets the next damping; rejections grow it 2, 4, 8... times):
// dividing it by ten after every step taken made each step along the valley cost a rejected
// trial and a taken one.
constexpr double kRefineConvergedSigmas = 1e-3;

StateVec refine_with_nuisance(const WindowEstimator::Prepared& p, StateVec x, double huber, int* evaluations) {
  constexpr int kMaxIterations = 30;
  constexpr double kMinDamping = 1e-9, kMaxDamping = 1e9;
  double damping = 1e-6;  // relative to the diagonal of the normal equations
  double growth = 2.0;    // of the damping at the next rejection
  Linearisation at, trial_at;
  linearise(p, x, huber, &at);
  ++*evaluations;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    bool stepped = false, converged = false;
    while (damping <= kMaxDamping) {
      NormalMat a = at.h;
      a.diagonal() += damping * at.h.diagonal();
      Cholesky chol;
      const bool factored = chol.compute(a);
      const StateVec delta = factored ? StateVec(-chol.solve(at.b)) : StateVec();
      if (!factored || !delta.allFinite()) {
        damping *= 10.0;
        continue;
      }
      // A step below 1 um and 1 urad changes nothing a reading can tell.
      if (delta.lpNorm<Eigen::Infinity>() < 1e-6) {
        converged = true;
        break;
      }
      // The step in the fit's own standard deviations (its information metric).
      const double h_step = delta.dot(at.h * delta);
      const double step_sd = std::sqrt(std::max(0.0, h_step));
      const StateVec trial = x + delta;
      linearise(p, trial, huber, &trial_at);
      ++*evaluations;
      if (trial_at.cost < at.cost) {
        // Nothing left to gain, or a step below kRefineConvergedSigmas: Gauss-Newton contracts
        // by 0.02-0.07 per step here, so what such a step leaves is ~1e-4 sd (track() stops at
        // 1e-2).
        converged = at.cost - trial_at.cost <= 1e-12 * at.cost || step_sd <= kRefineConvergedSigmas;
        // The cost is the residuals' squared sum: the linear model predicts a decrease of
        // -(2 b.delta + delta' h delta).
        const double predicted = -(2.0 * at.b.dot(delta) + h_step);
        const double rho = predicted > 0.0 ? (at.cost - trial_at.cost) / predicted : 0.0;
        const double shrink = 1.0 - std::pow(2.0 * rho - 1.0, 3);
        damping = std::max(kMinDamping, damping * std::max(1.0 / 3.0, shrink));
        growth = 2.0;
        x = trial;
        std::swap(at, trial_at);
        stepped = true;
        break;
      }
      // A step this short that still raises the cost: the minimum is within it, at the
      // resolution the fit is taken to (a reading at its field of view's edge makes a kink).
      if (step_sd <= kRefineConvergedSigmas) {
        converged = true;
        break;
      }
      damping *= growth;
      growth *= 2.0;
    }
    if (converged || !stepped) break;
  }
  return x;
}

// Information matrix J^T J of the normalised (non-robust) residuals of the readings at x, the
// prior left out (with_prior adds it).
NormalMat information(const WindowEstimator::Prepared& p, const StateVec& x) {
  const int n = p.dim();
  const auto m = static_cast<Eigen::Index>(p.rows.size());
  Eigen::MatrixXd& jac = p.jacobian;
  jac.resize(m, n);
  GradRow g;
  const StateTrig st(x, p);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& r = p.rows[static_cast<std::size_t>(i)];
    predict_row(p, r, st, &g);
    jac.row(i) = g * (1.0 / r.sigma);  // one division, not one per column
  }
  return gram(jac);
}

NormalMat with_prior(const WindowEstimator::Prepared& p, NormalMat h) {
  const int k = p.dim() - p.prior_offset;
  if (p.prior_rows() > 0) h.bottomRightCorner(k, k) += p.prior_info;
  return h;
}

// A tracker's linearisation at x: each reading's noise takes the odometry remainder at x (as
// the full procedure's final evaluation does), then the readings' information (non-robust), the
// robust normal equations with the prior, and the chi-square and cost of the result.
struct TrackLinearisation {
  NormalMat information;  // the readings' J^T J, no prior, no robust loss
  NormalMat h;            // robust J^T J with the prior
  StateVec b;
  bool robust_rows = false;  // some row beyond the Huber threshold: h is not information + prior
  double chi2 = 0.0, cost = 0.0;
};

void track_linearise(WindowEstimator::Prepared& p, const StateVec& x, double huber, TrackLinearisation* out) {
  const int n = p.dim();
  const auto m = static_cast<Eigen::Index>(p.rows.size());
  Eigen::MatrixXd& jac = p.jacobian;
  Eigen::VectorXd& res = p.residuals;
  Eigen::VectorXd& scale = p.huber_scale;
  jac.resize(m, n);
  res.resize(m);
  scale.resize(m);
  double chi2 = p.within_chi2, log_det = 0.0;
  bool robust_rows = false;
  const StateTrig st(x, p);
  GradRow g;
  for (Eigen::Index i = 0; i < m; ++i) {
    auto& r = p.rows[static_cast<std::size_t>(i)];
    const double predicted = predict_row(p, r, st, &g);
    const double remainder = row_remainder(p, r);
    if (remainder > 0.0) {
      r.sigma = row_sigma_with_remainder(r, remainder, g);
      log_det += 2.0 * std::log(r.sigma / r.sigma_reading);
    }
    const double inv_sigma = 1.0 / r.sigma;  // one division, not one per column
    const double e = (predicted - r.z) * inv_sigma;
    chi2 += e * e;
    double rr;
    robust(e, huber, &rr, &scale[i]);
    robust_rows = robust_rows || scale[i] != 1.0;
    jac.row(i) = g * inv_sigma;
    res[i] = scale[i] * rr;  // d(rr)/dx = scale de/dx: the robust gradient is J^T (scale rr)
  }
  out->information = gram(jac);
  out->h = out->information;
  if (robust_rows) {
    // Each row beyond the threshold weighs scale^2 in h: its outer product's lower triangle by
    // hand (Eigen's run-time-size outer product costs several times these n (n + 1) / 2 products).
    for (Eigen::Index i = 0; i < m; ++i) {
      if (scale[i] == 1.0) continue;
      const double w = scale[i] * scale[i] - 1.0;
      for (Eigen::Index c = 0; c < n; ++c) {
        const double wc = w * jac(i, c);
        for (Eigen::Index r = c; r < n; ++r) out->h(r, c) += wc * jac(i, r);
      }
    }
    for (Eigen::Index c = 1; c < n; ++c)
      for (Eigen::Index r = 0; r < c; ++r) out->h(r, c) = out->h(c, r);
  }
  out->b.noalias() = jac.transpose() * res;
  chi2 += add_prior(p, x, &out->h, &out->b);
  out->chi2 = chi2;
  out->cost = chi2 + log_det;
  out->robust_rows = robust_rows;
}

// The first `columns` columns of the inverse of a Cholesky factor L (the lower triangle of
// `factor`), by forward substitution; the rest zero. Written out: Eigen's blocked triangular
// solver spends ~20 k instructions on a 17 x 17 identity, several times this loop.
template <typename Mat>
Mat inverse_factor_columns(const Mat& factor, Eigen::Index columns) {
  const Eigen::Index n = factor.rows();
  Mat x = Mat::Zero(n, n);
  for (Eigen::Index j = 0; j < columns; ++j) {
    x(j, j) = 1.0 / factor(j, j);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = 0.0;
      for (Eigen::Index k = j; k < i; ++k) s += factor(i, k) * x(k, j);
      x(i, j) = -s / factor(i, i);
    }
  }
  return x;
}

// The leading 3 x 3 block of h^-1 = L^-T L^-1 from the first three columns of L^-1.
Eigen::Matrix3d leading_inverse_block(const NormalMat& l_inv) {
  Eigen::Matrix3d c;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b <= a; ++b) c(a, b) = c(b, a) = l_inv.col(a).dot(l_inv.col(b));
  return c;
}

// Covariance of x, y, heading (the leading 3x3 block of h^-1) from a symmetric information
// matrix, or nullopt when h is (numerically) singular. The test is on the matrix A scaled to unit
// diagonal, so that metres and radians compare: its smallest eigenvalue is 1 for independent
// directions and 0 when one direction is a combination of the others. Below 1e-10 the weakest
// combination is known 1e5 times worse than the axes suggest: no fix at all. `factor`: a
// Cholesky factorisation of h when the caller has one (a tracker's last step factored the same
// matrix); else it is formed here.
std::optional<Eigen::Matrix3d> pose_covariance(const NormalMat& h, const Cholesky* factor = nullptr) {
  const StateVec diag = h.diagonal();
  if (!(diag.minCoeff() > 0.0) || !h.allFinite()) return std::nullopt;
  // The inverse factor proves A regular when trace(A^-1) < 1 / kMinEigenvalue, because
  // lambda_min >= 1 / trace(A^-1) >= lambda_min / dim; with h = L L^T, A = S h S (S = diag(h)^-1/2)
  // and trace(A^-1) = sum_ij (L^-1)_ij^2 h_jj (Cholesky is exact under diagonal scaling, up to
  // rounding). Most windows take that; the eigen-decomposition decides the rest.
  constexpr double kMinEigenvalue = 1e-10;
  Cholesky own;
  if (!factor) {
    own.compute(h);
    factor = &own;
  }
  if (factor->ok()) {
    const NormalMat l_inv = inverse_factor_columns(factor->factor(), h.cols());
    double trace = 0.0;
    for (Eigen::Index j = 0; j < h.cols(); ++j) trace += l_inv.col(j).squaredNorm() * diag[j];
    if (std::isfinite(trace) && trace < 1.0 / kMinEigenvalue) return leading_inverse_block(l_inv);
  }
  const StateVec s = diag.cwiseSqrt().cwiseInverse();
  const NormalMat normalised = s.asDiagonal() * h * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<NormalMat> es(normalised);
  if (!(es.eigenvalues().minCoeff() > kMinEigenvalue)) return std::nullopt;
  const Eigen::Matrix3d cols = es.eigenvectors().topRows<3>() * es.eigenvalues().cwiseInverse().asDiagonal() *
                               es.eigenvectors().topRows<3>().transpose();
  const Eigen::Vector3d s3 = s.head<3>();
  return Eigen::Matrix3d(s3.asDiagonal() * cols * s3.asDiagonal());
}

// From the readings' information at the minimum: the covariance of x, y, heading and the heading
// information carried by the light. False (the result degenerate) when the information is singular.
// factor_with_prior: a Cholesky factorisation of with_prior(p, h_readings), when at hand.
bool report_information(const WindowEstimator::Prepared& p, const NormalMat& h_readings, WindowEstimator::Result* res,
                        const Cholesky* factor_with_prior = nullptr) {
  const int dim = p.dim();
  {
    // The heading's information from the light: the readings and the nuisance states' own prior,
    // the heading prior left out; every other state (position, nuisance) marginalised: the Schur
    // complement h_hh - h_ho h_oo^-1 h_oh = h_hh - |L^-1 h_oh|^2 with h_oo = L L^T. The others
    // must be determined without the heading: each pivot L_aa^2 must keep more than kMinPivot of
    // its diagonal h_aa (what the states before it leave of it), else the information stays 0.
    constexpr double kMinPivot = 1e-10;
    NormalMat h_light = h_readings;
    if (dim > 3) h_light.bottomRightCorner(dim - 3, dim - 3) += p.nuisance_prior_info;
    // Heading moved last: others = the leading dim - 1 rows and columns.
    NormalMat hoo(dim - 1, dim - 1);
    StateVec hoh(dim - 1);
    const auto other = [](int i) { return i < 2 ? i : i + 1; };
    for (int a = 0; a < dim - 1; ++a) {
      hoh[a] = h_light(other(a), 2);
      for (int b = 0; b < dim - 1; ++b) hoo(a, b) = h_light(other(a), other(b));
    }
    Cholesky llt;
    bool regular = llt.compute(hoo);
    for (int a = 0; regular && a < dim - 1; ++a) {
      const double l = llt.factor()(a, a);
      regular = l * l > kMinPivot * hoo(a, a);
    }
    if (regular) {
      const StateVec w = llt.solve_lower(hoh);
      res->heading_information_from_light = std::max(0.0, h_light(2, 2) - w.squaredNorm());
    }
  }
  const auto cov = pose_covariance(with_prior(p, h_readings), factor_with_prior);
  if (!cov) {
    res->status = WindowEstimator::Status::degenerate;
    res->message = "the readings do not determine the pose (singular information matrix)";
    return false;
  }
  res->covariance = *cov;
  return true;
}

// The prior on [heading, ego c_1.., neighbour c_1..]. Each is a linear map of the polynomial
// fits' errors (both vehicles' coefficients, white compass noise) and of the relative bias:
// heading - mean = e_ego,0 - e_nb,0 - e_bias, and each nuisance state = -e_c,j. Its covariance
// is that map applied to the fits' covariances; the square-root information whitens it.
void build_compass_prior(const WindowProblem& problem, WindowEstimator::Prepared* p) {
  p->has_prior = std::isfinite(problem.heading_prior_sigma) && problem.heading_prior_sigma > 0.0 &&
                 std::isfinite(problem.heading_prior_mean);
  p->prior_offset = p->has_prior ? 2 : 3;
  const int rows = (p->has_prior ? 1 : 0) + p->ne + p->nn;
  p->prior_sqrt_info.resize(0, 0);
  if (rows == 0) return;
  const bool white = p->ne + p->nn > 0 || (std::isfinite(problem.compass_white_sigma) && problem.compass_white_sigma > 0.0);
  const int ta = white ? problem.ego_motion->heading_terms() : 1;
  const int tb = white ? problem.neighbour_motion->heading_terms() : 1;
  // Fixed capacities (at most four terms per vehicle): the prior is formed per window update, and
  // heap matrices would cost that update an allocation each.
  constexpr int kMaxSources = 2 * (WindowEstimator::Prepared::kMaxNuisance + 1) + 1;
  constexpr int kMaxRows = 1 + 2 * WindowEstimator::Prepared::kMaxNuisance;
  using SourceMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxSources, kMaxSources>;
  using MapMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxSources>;
  using CovMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;
  SourceMat sources = SourceMat::Zero(ta + tb + 1, ta + tb + 1);
  if (white) {
    sources.topLeftCorner(ta, ta) = problem.ego_motion->coefficient_covariance(problem.compass_white_sigma);
    sources.block(ta, ta, tb, tb) = problem.neighbour_motion->coefficient_covariance(problem.compass_white_sigma);
  }
  const double bias_sigma = p->has_prior ? problem.heading_prior_sigma : 0.0;
  sources(ta + tb, ta + tb) = bias_sigma * bias_sigma;
  MapMat map = MapMat::Zero(rows, ta + tb + 1);
  int row = 0;
  if (p->has_prior) {
    map(row, 0) = 1.0;
    map(row, ta) = -1.0;
    map(row, ta + tb) = -1.0;
    ++row;
  }
  for (int j = 1; j <= p->ne; ++j) map(row++, j) = -1.0;
  for (int j = 1; j <= p->nn; ++j) map(row++, ta + j) = -1.0;
  const CovMat cov = map * sources * map.transpose();
  const Eigen::LLT<CovMat> llt(cov);
  if (llt.info() != Eigen::Success || !cov.allFinite()) {
    // A fit without spread in time (beacons at one instant): keep the heading prior only.
    p->ne = p->nn = 0;
    p->prior_offset = p->has_prior ? 2 : 3;
    p->prior_sqrt_info.resize(p->has_prior ? 1 : 0, p->has_prior ? 1 : 0);
    if (p->has_prior) {
      p->prior_sigma = std::sqrt(bias_sigma * bias_sigma + sources(0, 0) + sources(ta, ta));
      p->prior_sqrt_info(0, 0) = 1.0 / p->prior_sigma;
    }
    return;
  }
  p->prior_sqrt_info = inverse_factor_columns(llt.matrixLLT(), rows);
  if (p->has_prior) {
    p->prior_mean = problem.heading_prior_mean;
    p->prior_sigma = std::sqrt(cov(0, 0));
  }
}

// The full prior: the compasses' (above), then the odometry modes, independent of them with unit
// variance each (their basis carries the walk's scale).
// Its information, and the nuisance states' marginal information (the heading prior left out),
// are formed here once per window, block by block (the odometry block is the identity).
void build_prior(const WindowProblem& problem, WindowEstimator::Prepared* p) {
  build_compass_prior(problem, p);
  const int c = p->prior_rows(), k = 2 * p->no, kc = p->ne + p->nn;
  using PriorMat = WindowEstimator::Prepared::PriorMat;
  if (k > 0) {
    PriorMat info = PriorMat::Zero(c + k, c + k);
    info.topLeftCorner(c, c) = p->prior_sqrt_info;
    info.bottomRightCorner(k, k).setIdentity();
    p->prior_sqrt_info = info;
  }
  p->prior_info = PriorMat::Zero(c + k, c + k);
  p->nuisance_prior_info = PriorMat::Zero(kc + k, kc + k);
  if (c > 0) {
    const PriorMat compass = p->prior_sqrt_info.topLeftCorner(c, c).transpose() * p->prior_sqrt_info.topLeftCorner(c, c);
    p->prior_info.topLeftCorner(c, c) = compass;
    if (kc > 0) {
      // With a heading prior its row comes first. The inverse of the nuisance block of the compass
      // covariance is the Schur complement of the heading in the compass information.
      if (c > kc)
        p->nuisance_prior_info.topLeftCorner(kc, kc) =
            compass.bottomRightCorner(kc, kc) - compass.col(0).tail(kc) * compass.row(0).tail(kc) / compass(0, 0);
      else
        p->nuisance_prior_info.topLeftCorner(kc, kc) = compass;
    }
  }
  p->prior_info.bottomRightCorner(k, k).setIdentity();
  p->nuisance_prior_info.bottomRightCorner(k, k).setIdentity();
}

// What the odometry modes leave of the walk, as extra noise of each reading at state x: its
// position variance times the squared gradient of the reading with respect to the position.
// Treating it as independent per reading is an approximation (it is correlated in time, and
// small: 5 % of the walk's variance with four modes); it keeps the chi-square honest.
void add_odometry_remainder(WindowEstimator::Prepared* p, const StateVec& x) {
  if (!p->odometry_remainder) return;
  const StateTrig st(x, *p);
  GradRow g;
  for (auto& r : p->rows) {
    const double remainder = row_remainder(*p, r);
    if (!(remainder > 0.0)) continue;
    predict_row(*p, r, st, &g);
    r.sigma = row_sigma_with_remainder(r, remainder, g);
  }
}

// Sum of ln(sigma^2 / sigma_reading^2) over the readings: with the noise depending on the state
// (the odometry remainder), -2 ln(likelihood) is the chi-square plus this, up to a constant.
double noise_log_determinant(const WindowEstimator::Prepared& p) {
  if (!p.odometry_remainder) return 0.0;
  double d = 0.0;
  for (const auto& r : p.rows) d += 2.0 * std::log(r.sigma / r.sigma_reading);
  return d;
}

StateVec state_vector(const RelativeState& s, int dim) {
  StateVec x = StateVec::Zero(dim);
  x[0] = s.position.x();
  x[1] = s.position.y();
  x[2] = s.heading;
  return x;
}

}  // namespace

WindowEstimator::WindowEstimator(const VehicleConfig& ego, const ShotThermalParams& noise)
    : WindowEstimator(ego, noise, Options{}) {}

WindowEstimator::WindowEstimator(const VehicleConfig& ego, const ShotThermalParams& noise, const Options& options)
    : options_(options) {
  if (!(options.huber_threshold > 0.0)) throw std::invalid_argument("WindowEstimator::Options::huber_threshold must be > 0");
  if (options.max_function_evaluations < 1) throw std::invalid_argument("WindowEstimator::Options::max_function_evaluations must be >= 1");
  if (!(options.ambiguity_delta_chi2 >= 0.0)) throw std::invalid_argument("WindowEstimator::Options::ambiguity_delta_chi2 must be >= 0");
  if (!(options.ambiguity_separation_m >= 0.0)) throw std::invalid_argument("WindowEstimator::Options::ambiguity_separation_m must be >= 0");
  if (!(options.min_range_m >= 0.0)) throw std::invalid_argument("WindowEstimator::Options::min_range_m must be >= 0");
  if (options.default_start_bearings < 1) throw std::invalid_argument("WindowEstimator::Options::default_start_bearings must be >= 1");
  if (options.refined_starts < 1) throw std::invalid_argument("WindowEstimator::Options::refined_starts must be >= 1");
  if (!(options.merge_readings_s >= 0.0 && std::isfinite(options.merge_readings_s)))
    throw std::invalid_argument("WindowEstimator::Options::merge_readings_s must be finite and >= 0");
  if (options.odometry_modes < 0 || options.odometry_modes > Prepared::kMaxOdometryModes)
    throw std::invalid_argument("WindowEstimator::Options::odometry_modes must be in [0, " +
                                std::to_string(Prepared::kMaxOdometryModes) + "]");
  if (options.track_max_linearisations < 1)
    throw std::invalid_argument("WindowEstimator::Options::track_max_linearisations must be >= 1");
  if (!(options.track_max_step_sigmas > 0.0) || !(options.track_max_chi2_sigmas > 0.0) ||
      !(options.track_converged_sigmas > 0.0))
    throw std::invalid_argument("WindowEstimator::Options::track_*_sigmas must be > 0");
  if (ego.detectors.empty()) throw std::invalid_argument("WindowEstimator: the ego vehicle has no detectors");
  for (const auto& d : ego.detectors) {
    d.detector.validate();
    if (find_detector(d.detector_id))
      throw std::invalid_argument("WindowEstimator: duplicate detector_id " + std::to_string(d.detector_id));
    detectors_.push_back(DetectorModel{d, ShotThermalNoise(noise, d.detector.area_m2),
                                       Eigen::Vector2d(std::cos(d.boresight_rad), std::sin(d.boresight_rad))});
  }
}

const WindowEstimator::DetectorModel* WindowEstimator::find_detector(std::uint32_t id) const {
  for (const auto& d : detectors_)
    if (d.mounted.detector_id == id) return &d;
  return nullptr;
}

// A thread's Prepared for update() and estimate(), refilled by each call: its buffers keep their
// capacity, so a tracker's window update allocates nothing once warm (freeing and re-growing a
// hundred kilobytes per call cost page faults, an eighth of the update's time).
WindowEstimator::Prepared& WindowEstimator::scratch() {
  thread_local Prepared p;
  return p;
}

void WindowEstimator::Prepared::reset() {
  Prepared fresh;
  fresh.rows = std::move(rows);
  fresh.instants = std::move(instants);
  fresh.instant_states = std::move(instant_states);
  fresh.jacobian = std::move(jacobian);
  fresh.residuals = std::move(residuals);
  fresh.huber_scale = std::move(huber_scale);
  fresh.usable = std::move(usable);
  fresh.usable.clear();
  fresh.nb_poses = std::move(nb_poses);
  fresh.nb_poses.clear();
  fresh.open_buckets = std::move(open_buckets);
  fresh.merged = std::move(merged);
  fresh.rows.clear();
  fresh.instants.clear();
  // instant_states keeps its elements: each StateTrig overwrites them, and resizing a cleared
  // vector would construct them anew on every update.
  *this = std::move(fresh);
}

namespace {
// Options::merge_readings_s: the readings of one (detector, LED) pair in each bucket of that
// length (counted back from the reference time) become their mean, at their mean time with the
// spread of their times, and what the mean leaves of them (Reading::scatter_w2). The
// readings (p->usable) must come in time order; the result is in time order again (pairs of one
// bucket that share their times share the mean and spread, hence instants). It works in the
// Prepared's buffers: a tracker's update allocates nothing here once warm.
void merge_readings(double t_ref, double bucket_s, WindowEstimator::Prepared* p) {
  using Reading = WindowEstimator::Prepared::Reading;
  using Open = WindowEstimator::Prepared::OpenBucket;
  const std::vector<Reading>& in = p->usable;
  std::vector<Open>& open = p->open_buckets;
  std::vector<Reading>& out = p->merged;
  open.clear();
  out.clear();
  const auto close = [&](const Open& a) {
    Reading m = in[a.first];
    const double t0 = m.time_s, mean_dt = a.dt_sum / a.count, mean_z = a.rss_sum / a.count;
    // Centred times d and readings e of the bucket: the moments of its orthogonal polynomials
    // 1, d and q = d^2 - mean(d^2) - (S3 / S2) d, and the readings' projections on them.
    double s2 = 0.0, s3 = 0.0, s4 = 0.0, de = 0.0, d2e = 0.0, ee = 0.0;
    for (std::size_t i = a.first; i <= a.last; ++i) {
      if (in[i].pair != a.pair) continue;
      const double d = in[i].time_s - t0 - mean_dt, e = in[i].rss_w - mean_z;
      s2 += d * d;
      s3 += d * d * d;
      s4 += d * d * d * d;
      de += d * e;
      d2e += d * d * e;
      ee += e * e;
    }
    m.time_s = t0 + mean_dt;
    m.time_spread_s = std::sqrt(s2 / a.count);
    m.rss_w = mean_z;
    m.count = a.count;
    m.scatter_w2 = ee;
    m.scatter_dof = a.count - 1;
    // Times that spread by less than 1 ns have no slope (one instant, or rounding).
    if (m.time_spread_s > 1e-9) {
      // The slope and curvature in time are left out: in the demo's SUMO traffic the model's
      // slope differed from the readings' by many times their noise (inside 50 ms the relative
      // path is the matcher's interpolated odometry, bent by its walk; every reading a row, that
      // is part of what each reading's noise takes as the walk's remainder). Their share of the
      // noise is counted at the rest's mean, so that a bucket keeps its degrees of freedom; with
      // fewer than two left to take the mean of (four readings or fewer) it gives up theirs.
      m.scatter_w2 -= de * de / s2;
      --m.scatter_dof;
      const double qq = s4 - s2 * s2 / a.count - s3 * s3 / s2;  // |q|^2
      if (a.count >= 3 && qq > 1e-9 * s2 * s2 / a.count) {
        const double qe = d2e - s3 / s2 * de;  // q . e (e sums to zero)
        m.scatter_w2 -= qe * qe / qq;
        --m.scatter_dof;
      }
      if (m.scatter_dof >= 2) {
        const int given_up = a.count - 1 - m.scatter_dof;
        m.scatter_w2 *= static_cast<double>(m.scatter_dof + given_up) / m.scatter_dof;
        m.scatter_dof += given_up;
      }
    } else {
      m.time_spread_s = 0.0;
    }
    m.scatter_w2 = std::max(0.0, m.scatter_w2);
    out.push_back(m);
  };
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Reading& r = in[i];
    const double bucket = std::floor((t_ref - r.time_s) / bucket_s);
    auto it = std::find_if(open.begin(), open.end(), [&](const Open& a) { return a.pair == r.pair; });
    if (it != open.end() && !(it->bucket == bucket)) {
      close(*it);
      open.erase(it);
      it = open.end();
    }
    if (it == open.end()) open.push_back({r.pair, bucket, 0.0, r.rss_w, 1, i, i});
    else {
      it->dt_sum += r.time_s - in[it->first].time_s;
      it->rss_sum += r.rss_w;
      ++it->count;
      it->last = i;
    }
  }
  for (const auto& a : open) close(a);
  // Into time order, stably: buckets close in the order their pairs' next readings arrive, so
  // each is at most a few places late. Insertion takes those few steps each, and no buffer (as
  // std::stable_sort's would be, per update).
  for (std::size_t i = 1; i < out.size(); ++i)
    for (std::size_t j = i; j > 0 && out[j].time_s < out[j - 1].time_s; --j) std::swap(out[j], out[j - 1]);
  std::swap(p->usable, out);
}

// The odometry walk's modes at s = t_ref - t in [0, T] (Prepared::no > 0): mode j is
// sqrt(lambda_j) phi_j(s) with phi_j = sqrt(2/T) sin(w_j s / T), lambda_j = rate T^2 / w_j^2,
// w_j = (j + 1/2) pi (the Karhunen-Loeve expansion of a Wiener process on [0, T]).
Eigen::Matrix<double, 1, WindowEstimator::Prepared::kMaxOdometryModes> odometry_basis(const WindowEstimator::Prepared& p,
                                                                                       double s) {
  Eigen::Matrix<double, 1, WindowEstimator::Prepared::kMaxOdometryModes> basis;
  basis.setZero();
  // sin((j + 1/2) a) for j = 0, 1, ... by the recurrence sin(b + a) = 2 cos(a) sin(b) -
  // sin(b - a), from sin(-a/2) and sin(a/2): one sine, not one per mode.
  const double a = kPi * s / p.odometry_span_s, half = std::sin(0.5 * a), two_cos = 2.0 - 4.0 * half * half;
  double before = -half, sine = half;
  for (int j = 0; j < p.no; ++j) {
    basis[j] = p.odometry_scale_m / ((j + 0.5) * kPi) * sine;
    const double next = two_cos * sine - before;
    before = sine;
    sine = next;
  }
  return basis;
}
}  // namespace

void WindowEstimator::prepare(const WindowProblem& problem, Prepared& p, std::string* why_empty, bool merge) const {
  p.reset();
  if (!problem.neighbour || !problem.ego_motion || !problem.neighbour_motion) {
    *why_empty = "window problem without neighbour configuration or motion";
    return;
  }
  int unknown = 0, saturated = 0, bad = 0, invalid_emitter = 0;
  // Readings of one instant share both vehicles' poses, and readings of one (LED, detector)
  // pair share the channel constants: compute each once.
  struct PairConstants {
    std::uint32_t led, det;
    const MountedEmitter* emitter;  // nullptr: an unknown id (det too)
    const DetectorModel* detector;
    bool forms_channel;             // false: the emitter's parameters form no channel with it
    double k, m, n, fov, cos_fov;
    Eigen::Vector2d led_dir;  // the LED's boresight in the neighbour's body frame
  };
  std::vector<PairConstants> pairs;
  const bool white = std::isfinite(problem.compass_white_sigma) && problem.compass_white_sigma > 0.0;
  if (white) {
    p.ne = std::min(Prepared::kMaxNuisance, problem.ego_motion->heading_terms() - 1);
    p.nn = std::min(Prepared::kMaxNuisance, problem.neighbour_motion->heading_terms() - 1);
  }
  p.usable.reserve(problem.observations.size());
  // The pair of each reading, looked up once per pair (the readings cycle through a few): its
  // ids resolved, its channel formed, or why its readings are left out.
  const auto pair_of = [&](const RssObservation& o) -> std::size_t {
    for (std::size_t i = 0; i < pairs.size(); ++i)
      if (pairs[i].led == o.led_id && pairs[i].det == o.detector_id) return i;
    PairConstants pc{o.led_id, o.detector_id, problem.neighbour->find_emitter(o.led_id), find_detector(o.detector_id),
                     false, 0.0, 0.0, 0.0, 0.0, 0.0, Eigen::Vector2d::Zero()};
    if (pc.emitter && pc.detector) {
      // The emitter comes from the neighbour's beacons: data, not configuration. One that forms
      // no channel with this detector (non-finite or vanishing constants) leaves its readings out.
      try {
        const Channel ch(pc.emitter->emitter, pc.detector->mounted.detector);
        pc.forms_channel = true;
        pc.k = ch.k();
        pc.m = ch.lambertian_order();
        pc.n = ch.noise_w();
        pc.fov = ch.fov_rad();
        pc.cos_fov = std::cos(ch.fov_rad());
        pc.led_dir = Eigen::Vector2d(std::cos(pc.emitter->boresight_rad), std::sin(pc.emitter->boresight_rad));
      } catch (const std::invalid_argument&) {
      }
    }
    pairs.push_back(pc);
    return pairs.size() - 1;
  };
  for (const auto& o : problem.observations) {
    const std::size_t pi = pair_of(o);
    const PairConstants& pc = pairs[pi];
    if (!pc.emitter || !pc.detector) {
      ++unknown;
      continue;
    }
    if (!std::isfinite(o.rss_w) || !std::isfinite(o.time_s)) {
      ++bad;
      continue;
    }
    if (o.rss_w >= options_.saturation_w) {
      ++saturated;
      continue;
    }
    if (!pc.forms_channel) {
      ++invalid_emitter;
      continue;
    }
    p.usable.push_back({o.time_s, o.rss_w, 0.0, 1, static_cast<int>(pi)});
  }
  p.readings = static_cast<int>(p.usable.size());
  if (merge && options_.merge_readings_s > 0.0) merge_readings(problem.reference_time_s, options_.merge_readings_s, &p);
  p.rows.reserve(p.usable.size());
  p.instants.reserve(p.usable.size());
  // The neighbour's pose at each instant, for the LED geometry of its rows.
  std::vector<Prepared::NeighbourPose>& nb_at = p.nb_poses;
  // The instant at time t: one of the last two (a merged row's two points, shared by the pairs
  // of its bucket), else a new one.
  const auto instant_at = [&](double t) -> int {
    const int n = static_cast<int>(p.instants.size());
    for (int back = 1; back <= 2 && back <= n; ++back)
      if (p.instants[static_cast<std::size_t>(n - back)].time_s == t) return n - back;
    LocalTrajectory::PoseJacobian eg_jac, nb_jac;
    const Pose2 nb_pose = problem.neighbour_motion->relative_pose(t, p.nn > 0 ? &nb_jac : nullptr);
    nb_at.push_back({nb_pose, nb_pose.rotation()});
    const Pose2 eg = problem.ego_motion->relative_pose(t, p.ne > 0 ? &eg_jac : nullptr);
    Prepared::Instant in;
    in.time_s = t;
    in.ego_rot_t = rot(-eg.yaw);
    in.ego_pos = eg.position;
    in.ego_yaw = eg.yaw;
    in.ego_pos_jac.setZero();
    in.ego_yaw_jac.setZero();
    in.nb_pos_jac.setZero();
    in.nb_yaw_jac.setZero();
    for (int j = 0; j < p.ne; ++j) {
      in.ego_pos_jac.col(j) = eg_jac.block<2, 1>(0, j);
      in.ego_yaw_jac[j] = eg_jac(2, j);
    }
    for (int j = 0; j < p.nn; ++j) {
      in.nb_pos_jac.col(j) = nb_jac.block<2, 1>(0, j);
      in.nb_yaw_jac[j] = nb_jac(2, j);
    }
    in.odometry_basis.setZero();
    in.odometry_remainder = 0.0;
    p.instants.push_back(in);
    return n;
  };
  for (const Prepared::Reading& o : p.usable) {
    const PairConstants* pc = &pairs[static_cast<std::size_t>(o.pair)];
    const MountedEmitter* led = pc->emitter;
    const DetectorModel* det = pc->detector;
    Prepared::Row r;
    // The LED = neighbour centre + R(yaw) mount: it moves with the centre and swings with the yaw.
    const auto place = [&](int instant, Eigen::Vector2d* led_pos, Eigen::Vector2d* swing, Eigen::Vector2d* led_dir) {
      const Prepared::NeighbourPose& at = nb_at[static_cast<std::size_t>(instant)];
      const Eigen::Vector2d mount = at.rotation * led->mount;
      *led_pos = at.pose.position + mount;
      *swing = perp(mount);
      *led_dir = at.rotation * pc->led_dir;
    };
    if (o.time_spread_s > 0.0) {
      r.instant = instant_at(o.time_s - o.time_spread_s);
      r.twin_instant = instant_at(o.time_s + o.time_spread_s);
      place(r.twin_instant, &r.twin_led_in_nb_ref, &r.twin_swing, &r.twin_led_dir_in_nb_ref);
    } else {
      r.instant = instant_at(o.time_s);
    }
    place(r.instant, &r.led_in_nb_ref, &r.swing, &r.led_dir_in_nb_ref);
    r.led_yaw_in_nb_ref = nb_at[static_cast<std::size_t>(r.instant)].pose.yaw + led->boresight_rad;
    r.pd_mount = det->mounted.mount;
    r.pd_yaw = det->mounted.boresight_rad;
    r.pd_dir = det->boresight;
    r.k = pc->k;
    r.m = pc->m;
    r.n = pc->n;
    r.fov = pc->fov;
    r.cos_fov = pc->cos_fov;
    r.z = o.rss_w;
    // A mean of count readings: its own noise falls with their number (the odometry remainder,
    // common to them, does not).
    const double one_sigma = det->noise.sigma_w(std::max(0.0, o.rss_w - r.n));
    r.sigma = r.sigma_reading = one_sigma / std::sqrt(static_cast<double>(o.count));
    if (o.count > 1) {
      p.within_chi2 += o.scatter_w2 / (one_sigma * one_sigma);
      p.within_dof += o.scatter_dof;
    }
    p.rows.push_back(r);
  }
  // The odometry walk, zero at t_ref and growing backwards over the window's span T, in modes
  // (odometry_basis) and what they leave of its variance.
  const double rate = problem.odometry_variance_rate;
  double span = 0.0;
  for (const auto& in : p.instants) span = std::max(span, problem.reference_time_s - in.time_s);
  if (std::isfinite(rate) && rate > 0.0 && span > 0.0) {
    p.no = options_.odometry_modes;
    p.odometry_span_s = span;
    p.odometry_scale_m = std::sqrt(2.0 * rate * span);
    for (std::size_t i = 0; i < p.instants.size(); ++i) {
      auto& in = p.instants[i];
      const double s_k = std::clamp(problem.reference_time_s - in.time_s, 0.0, span);
      in.odometry_basis = odometry_basis(p, s_k);
      in.odometry_remainder = std::max(0.0, rate * s_k - in.odometry_basis.squaredNorm());
      if (in.odometry_remainder > 0.0) p.odometry_remainder = true;
    }
  }
  build_prior(problem, &p);
  if (p.rows.empty())
    *why_empty = "no usable readings (" + std::to_string(unknown) + " unknown ids, " + std::to_string(saturated) +
                 " saturated, " + std::to_string(bad) + " non-finite, " + std::to_string(invalid_emitter) +
                 " of an emitter that forms no channel)";
}

std::vector<RelativeState> WindowEstimator::default_starts(const WindowProblem& problem, const Prepared& prep) const {
  // For the strongest reading of each detector: a fan of bearings across its field of view; at
  // each, the range that explains the reading with the prior heading. Cheap, and it puts one
  // start in the basin of every minimum the fan crosses.
  std::vector<RelativeState> starts;
  std::vector<const Prepared::Row*> strongest;
  for (const auto& r : prep.rows) {
    auto it = std::find_if(strongest.begin(), strongest.end(), [&](const Prepared::Row* s) {
      return s->pd_mount == r.pd_mount && s->pd_yaw == r.pd_yaw;
    });
    if (it == strongest.end()) strongest.push_back(&r);
    else if (r.z - r.n > (*it)->z - (*it)->n) *it = &r;
  }
  const std::vector<double> headings = prep.has_prior ? std::vector<double>{prep.prior_mean} : std::vector<double>{0.0, kPi};
  const int nb = options_.default_start_bearings;
  for (const Prepared::Row* r : strongest) {
    const double q = r->z - r->n;
    if (!(q > 0.0)) continue;
    for (double psi : headings) {
      for (int j = 0; j < nb; ++j) {
        const double f = nb == 1 ? 0.0 : -0.95 + 1.9 * j / (nb - 1);
        const double bearing = r->pd_yaw + f * r->fov;  // in the ego frame at t_k
        const Prepared::Instant& in = prep.instants[static_cast<std::size_t>(r->instant)];
        const double led_yaw = psi + r->led_yaw_in_nb_ref - in.ego_yaw;
        const double phi = wrap_pi(bearing + kPi - led_yaw), theta = wrap_pi(bearing - r->pd_yaw);
        if (!(std::abs(phi) < kHalfPi)) continue;
        const double range = std::sqrt(r->k * std::pow(std::cos(phi), r->m) * std::cos(theta) / q);
        const Eigen::Vector2d led_t = r->pd_mount + range * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        const Eigen::Vector2d led_ref = in.ego_pos + rot(in.ego_yaw) * led_t;
        RelativeState s;
        s.heading = psi;
        s.position = led_ref - rot(psi) * r->led_in_nb_ref;
        starts.push_back(s);
      }
    }
  }
  (void)problem;
  return starts;
}

double WindowEstimator::predict(const WindowProblem& problem, const RssObservation& obs, const RelativeState& state) const {
  WindowProblem one = problem;
  one.observations = {obs};
  std::string why;
  Prepared p;
  prepare(one, p, &why);
  if (p.rows.empty()) return std::numeric_limits<double>::quiet_NaN();
  return predict_row(p, p.rows.front(), StateTrig(state_vector(state, p.dim()), p), nullptr);
}

Eigen::Matrix3d WindowEstimator::crlb(const WindowProblem& problem, const RelativeState& truth) const {
  std::string why;
  Prepared p;
  prepare(problem, p, &why, /*merge=*/false);
  const StateVec x = state_vector(truth, p.dim());
  // The bound uses the noise at the true reading, not at the (noisy) measured one.
  const StateTrig st(x, p);
  for (auto& r : p.rows) r.z = predict_row(p, r, st, nullptr);
  add_odometry_remainder(&p, x);
  const auto cov = pose_covariance(with_prior(p, information(p, x)));
  return cov ? *cov
             : Eigen::Matrix3d(Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()).asDiagonal());
}

namespace {

// The nuisance states at x as a tracker carries them (Result::Nuisance).
WindowEstimator::Result::Nuisance nuisance_at(const WindowProblem& problem, const WindowEstimator::Prepared& p,
                                              const StateVec& x) {
  WindowEstimator::Result::Nuisance n;
  n.reference_time_s = problem.reference_time_s;
  const auto corrected = [&](const LocalTrajectory& t, int offset, int states) {
    const Eigen::VectorXd& c = t.heading_coefficients();
    Eigen::VectorXd h = c.tail(c.size() - 1);
    for (int j = 0; j < states; ++j) h[j] += x[offset + j];
    return h;
  };
  n.ego_heading = corrected(*problem.ego_motion, 3, p.ne);
  n.neighbour_heading = corrected(*problem.neighbour_motion, 3 + p.ne, p.nn);
  n.odometry_modes = x.tail(2 * p.no);
  return n;
}

// The carried nuisance states into x: each heading polynomial shifted to the new reference time
// (c'_j = sum_i>=j c_i C(i, j) dt^(i-j)), less the new fit's coefficients.
void carry_nuisance(const WindowProblem& problem, const WindowEstimator::Prepared& p,
                    const WindowEstimator::Result::Nuisance& n, StateVec* x) {
  const double dt = problem.reference_time_s - n.reference_time_s;
  if (!std::isfinite(dt)) return;
  const auto into = [&](const Eigen::VectorXd& previous, const LocalTrajectory& t, int offset, int states) {
    if (previous.size() == 0) return;  // nothing carried: the states start at zero
    const Eigen::VectorXd& fit = t.heading_coefficients();
    for (int j = 1; j <= states; ++j) {
      double shifted = 0.0, binomial = 1.0, power = 1.0;  // C(i, j) and dt^(i - j), from i = j up
      for (int i = j; i <= previous.size(); ++i) {
        shifted += previous[i - 1] * binomial * power;
        binomial = binomial * (i + 1) / (i + 1 - j);
        power *= dt;
      }
      (*x)[offset + j - 1] = shifted - fit[j];
    }
  };
  into(n.ego_heading, *problem.ego_motion, 3, p.ne);
  into(n.neighbour_heading, *problem.neighbour_motion, 3 + p.ne, p.nn);
  if (n.odometry_modes.size() == 2 * p.no) x->tail(2 * p.no) = n.odometry_modes;
}

// The carried pose (x's first three states) carried again from t_prev, the previous reference
// time, by the motion as the carried nuisance states (carry_nuisance, in x) correct it. The caller
// carried it by the new window's trajectories as fitted (carry_relative_state); the states
// beside it say that this motion is off: each heading polynomial's correction turns and moves its
// vehicle between the two times, and the odometry walk moves the ego. The pose and the states
// agree only when the pose is carried by the corrected motion. In windows slid by 0.1 s the pose
// carried as fitted is typically ~10 standard deviations of the full state from the window's
// minimum (1-5 of its own marginal: the pose given the nuisance states is far sharper), and took
// a Gauss-Newton step more than the pose carried so (3.06 -> 2.26 linearisations, 1 PD).
void recarry_pose(const WindowProblem& problem, const WindowEstimator::Prepared& p, double t_prev, StateVec* x) {
  const LocalTrajectory& ego = *problem.ego_motion;
  const LocalTrajectory& nb = *problem.neighbour_motion;
  const double t_ref = problem.reference_time_s;
  if (!std::isfinite(t_prev) || t_prev > t_ref || t_prev < std::max(ego.first_time_s(), nb.first_time_s())) return;
  LocalTrajectory::PoseJacobian ego_jac, nb_jac;
  const Pose2 e = ego.relative_pose(t_prev, &ego_jac), n = nb.relative_pose(t_prev, &nb_jac);
  Pose2 ec = e, nc = n;
  for (int j = 0; j < p.ne; ++j) {
    ec.position += ego_jac.block<2, 1>(0, j) * (*x)[3 + j];
    ec.yaw += ego_jac(2, j) * (*x)[3 + j];
  }
  for (int j = 0; j < p.nn; ++j) {
    nc.position += nb_jac.block<2, 1>(0, j) * (*x)[3 + p.ne + j];
    nc.yaw += nb_jac(2, j) * (*x)[3 + p.ne + j];
  }
  if (p.no > 0) {
    const auto basis = odometry_basis(p, std::min(t_ref - t_prev, p.odometry_span_s));
    for (int j = 0; j < p.no; ++j) ec.position -= basis[j] * x->segment<2>(p.odometry_offset() + 2 * j);
  }
  RelativeState carried;
  carried.position = x->head<2>();
  carried.heading = (*x)[2];
  const RelativeState again = carry_by(carry_back_by(carried, e, n), ec, nc);
  x->head<2>() = again.position;
  (*x)[2] = again.heading;
}

// The fields of a result that the readings and the model fix, whatever the fit.
void describe_window(const WindowEstimator::Prepared& prep, WindowEstimator::Result* res) {
  const int dim = prep.dim();
  res->nuisance_states = dim - 3;
  res->heading_prior_sigma = prep.prior_sigma;
  res->observations_used = prep.readings;
  res->rows = static_cast<int>(prep.rows.size());
  res->degrees_of_freedom = static_cast<int>(prep.rows.size()) + prep.within_dof + prep.prior_rows() - dim;
}

}  // namespace

WindowEstimator::Result WindowEstimator::update(const WindowProblem& problem, const Carried& carried) const {
  std::vector<RelativeState> starts{carried.state};
  starts.insert(starts.end(), carried.alternatives.begin(), carried.alternatives.end());
  Result res;
  Prepared& prep = scratch();
  prepare(problem, prep, &res.message);
  if (prep.rows.empty()) {
    res.status = Status::no_observations;
    return res;
  }
  describe_window(prep, &res);
  // An ambiguous previous result keeps the full search: both minima stay visible.
  if (carried.alternatives.empty()) {
    Result tracked = res;
    const TrackOutcome outcome = track(problem, prep, carried, &tracked);
    if (outcome == TrackOutcome::tracked) return tracked;
    res.evaluations = tracked.evaluations;
    for (auto& r : prep.rows) r.sigma = r.sigma_reading;  // the search starts from the readings' own noise
    if (outcome == TrackOutcome::poor_fit) return search(problem, prep, starts, std::move(res), /*known_minimum=*/true);
  }
  return search(problem, prep, starts, std::move(res));
}

// Gauss-Newton on the full state from the carried one. Each step must be shorter than the last
// (in the information metric): from inside the minimum's basin it converges about
// quadratically, so a step that does not shrink means a start that is not this window's minimum.
// It stops once the step just taken (and applied) is below track_converged_sigmas: the steps
// contract by 0.02-0.07 each in the window benchmark and up to 0.25 in the urban replay (the
// residuals are not zero), so what is left is ~1e-3 sigma.
WindowEstimator::TrackOutcome WindowEstimator::track(const WindowProblem& problem, Prepared& prep, const Carried& carried, Result* res) const {
  const int dim = prep.dim();
  StateVec x = state_vector(carried.state, dim);
  carry_nuisance(problem, prep, carried.nuisance, &x);
  recarry_pose(problem, prep, carried.nuisance.reference_time_s, &x);
  if (!x.allFinite()) return TrackOutcome::failed;
  TrackLinearisation at;
  Cholesky llt;
  double last_step = std::numeric_limits<double>::infinity();
  bool converged = false;
  for (int k = 0; k < options_.track_max_linearisations && !converged; ++k) {
    track_linearise(prep, x, options_.huber_threshold, &at);
    ++res->evaluations;
    // Cholesky: h is positive definite wherever the window determines the state; where it
    // fails, the full search decides.
    if (!llt.compute(at.h)) return TrackOutcome::failed;
    const StateVec delta = -llt.solve(at.b);
    const double step = std::sqrt(std::max(0.0, -delta.dot(at.b)));  // in standard deviations of the fit: h delta = -b
    if (!delta.allFinite() || !(step < last_step)) return TrackOutcome::failed;
    if (k == 0) {
      // The jump test is on the pose alone, against its marginal covariance: the nuisance states
      // of consecutive windows differ by their own sigma (one compass reading in, one out moves
      // the polynomial fits), and they are nearly linear, so Gauss-Newton takes that in stride.
      const Eigen::Matrix3d pose_cov = leading_inverse_block(inverse_factor_columns(llt.factor(), 3));
      const Eigen::Vector3d d = delta.head<3>();
      const double pose_step2 = d.dot(pose_cov.ldlt().solve(d));
      if (!(pose_step2 <= options_.track_max_step_sigmas * options_.track_max_step_sigmas)) return TrackOutcome::failed;
    }
    // The step is applied: what it leaves is far below the fit's precision, and the chi-square
    // and information at its start are the minimum's to within its square. Gauss-Newton contracts
    // linearly here (by the ratio of consecutive steps, 0.02-0.07), so from the second step on
    // what a step leaves is about step^2 / previous step: a step of 0.022 after one of 0.45
    // leaves ~1e-3, and needs no further linearisation to show it (a third of a typical update's).
    // Only a step below ten times the tolerance is extrapolated so: even at the slowest contraction
    // seen in the window benchmark (0.07) it leaves under 0.7 of the tolerance. The urban replay's
    // first steps contract by up to 0.25 (rows beyond the Huber threshold), but its later ones
    // faster: the step after one that passes came out 2-15 times below step^2 / previous step.
    // The chi-square and cost at its start exceed the minimum's by the step's square (up to
    // 0.01), which the linear model's decrease removes (below). Three times the tolerance took a
    // third linearisation in half of the windows slid by 0.1 s, for steps of 0.03-0.1 whose next
    // step was below 0.003.
    x += delta;
    const double tol = options_.track_converged_sigmas;
    converged = step <= tol || (k > 0 && step <= 10.0 * tol && step * step / last_step <= tol);
    last_step = step;
  }
  if (!converged) return TrackOutcome::failed;
  x[2] = wrap_pi(x[2]);
  if (!x.allFinite() || x.head<2>().norm() < options_.min_range_m) return TrackOutcome::failed;
  const double dof = res->degrees_of_freedom;
  if (!(dof > 0.0 && at.chi2 <= dof + options_.track_max_chi2_sigmas * std::sqrt(2.0 * dof))) {
    prep.tracked_minimum = x;
    return TrackOutcome::poor_fit;
  }
  res->state.position = x.head<2>();
  res->state.heading = x[2];
  // At the step's end: less the linear model's decrease over the last step, its square (h delta = -b).
  const double decrease = last_step * last_step;
  res->chi2 = std::max(0.0, at.chi2 - decrease);
  res->cost = at.cost - decrease;
  res->nuisance = nuisance_at(problem, prep, x);
  // The last step factored the information with the prior, unless a row was beyond the Huber threshold.
  if (!report_information(prep, at.information, res, at.robust_rows ? nullptr : &llt)) return TrackOutcome::failed;  // the search reports it
  res->status = Status::ok;
  res->tracked = true;
  return TrackOutcome::tracked;
}

WindowEstimator::Result WindowEstimator::estimate(const WindowProblem& problem, const std::vector<RelativeState>& starts_in) const {
  Result res;
  Prepared& prep = scratch();  // not const: the odometry remainder updates its noise
  prepare(problem, prep, &res.message);
  if (prep.rows.empty()) {
    res.status = Status::no_observations;
    return res;
  }
  describe_window(prep, &res);
  return search(problem, prep, starts_in, std::move(res));
}

WindowEstimator::Result WindowEstimator::search(const WindowProblem& problem, Prepared& prep,
                                                const std::vector<RelativeState>& starts_in, Result res,
                                                bool known_minimum) const {
  const int dim = prep.dim();
  std::vector<RelativeState> starts = starts_in;
  const bool given_starts = !starts_in.empty();
  if (starts.empty()) {
    // Screen the fan by its chi-square and refine only the most promising starts: a start in a
    // basin already fits better than one where half the readings are predicted dark.
    starts = default_starts(problem, prep);
    std::vector<std::pair<double, RelativeState>> scored;
    for (const auto& st : starts)
      scored.push_back({robust_cost(prep, state_vector(st, dim), std::numeric_limits<double>::infinity(),
                                    /*within=*/false, /*pose_only=*/true),
                        st});
    const std::size_t keep = std::min<std::size_t>(scored.size(), static_cast<std::size_t>(options_.refined_starts));
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(keep), scored.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
    starts.clear();
    for (std::size_t i = 0; i < keep; ++i) starts.push_back(scored[i].second);
  }
  if (starts.empty()) {
    res.status = Status::degenerate;
    res.message = "no admissible start: the readings fit no bearing inside the detectors' fields of view";
    return res;
  }

  struct Minimum {
    StateVec x;
    double chi2;
    double cost;  // -2 ln likelihood up to a constant: what ranks the minima
    bool converged;
  };
  std::vector<Minimum> minima;
  constexpr double kNoLoss = std::numeric_limits<double>::infinity();  // robust_cost without Huber: chi-square
  // Two states closer than this reached the same minimum.
  const auto same_minimum = [](const StateVec& a, const StateVec& b) {
    return (a.head<2>() - b.head<2>()).norm() < 1e-3 && std::abs(wrap_pi(a[2] - b[2])) < 1e-4;
  };
  // The pose by LM from every start (the nuisance states at zero); starts that reach the same
  // pose are merged before the costlier fit of the nuisance states. A start whose iterate comes
  // within one standard deviation of a pose minimum already found (in that minimum's pose-only
  // information) is in its basin: it stops there. Without that, a far neighbour's fan took all
  // eight starts down one flat valley to eight points centimetres apart (a fraction of a sigma),
  // and refined each with the nuisance states: in the urban replay 7 of 8 pose fits of most cold
  // starts, and their refinements, repeated the first.
  struct PoseMinimum {
    StateVec x;
    double cost;
    bool converged;
    bool basin = false;    // an LM minimum, with its information (a given start as it is: not)
    Eigen::Matrix3d info = Eigen::Matrix3d::Zero();  // pose-only J^T J (robust rows and the heading prior) at x
  };
  std::vector<PoseMinimum> poses;
  const auto in_a_basin = [&](const Eigen::Vector3d& pose) {
    return std::any_of(poses.begin(), poses.end(), [&](const PoseMinimum& m) {
      if (!m.basin) return false;
      Eigen::Vector3d d = pose - m.x.head<3>();
      d[2] = wrap_pi(d[2]);
      return d.dot(m.info * d) < 1.0;
    });
  };
  for (const auto& s : starts) {
    // With nuisance states the refinement follows, from where this stops, and stops at
    // kRefineConvergedSigmas itself.
    const double tol = dim > 3 ? kPoseTolWithNuisance : kPoseTol;
    const double converged_sigmas = dim > 3 ? kRefineConvergedSigmas : 0.0;
    const PoseFit fit = fit_pose(prep, Eigen::Vector3d(s.position.x(), s.position.y(), s.heading),
                                 options_.huber_threshold, tol, converged_sigmas, options_.max_function_evaluations,
                                 &res.evaluations, in_a_basin);
    const double cost = fit.cost;
    if (!fit.merged && fit.pose.allFinite() && fit.pose.head<2>().norm() >= options_.min_range_m) {
      StateVec x = StateVec::Zero(dim);
      x.head<3>() = fit.pose;
      const auto same = std::find_if(poses.begin(), poses.end(), [&](const PoseMinimum& m) { return same_minimum(m.x, x); });
      if (same == poses.end()) poses.push_back({x, cost, fit.converged, true, fit.info});
      else if (cost < same->cost) *same = {x, cost, fit.converged || same->converged, true, fit.info};
    }
    // A given start (a tracker's carried estimate) is also refined as it is: the pose-only fit
    // takes the noisy heading polynomials as exact and can drag the pose along the valley of
    // lateral offset against heading into the basin of another full-state minimum (2 % of the
    // draws of WindowCompassNoise's queue without this). With a known minimum (the fast path's,
    // from the carried start) that one stands for it.
    if (given_starts && dim > 3 && !known_minimum) poses.push_back({state_vector(s, dim), cost, true});
  }
  // From here the readings' noise includes the odometry remainder at the minimum at hand. A
  // nearer pose has larger gradients and so more remainder noise, which would lower its
  // chi-square by itself: the minima are ranked by the likelihood, the noise's size included.
  const auto keep = [&](const StateVec& x, bool converged) {
    add_odometry_remainder(&prep, x);
    const double chi2 = robust_cost(prep, x, kNoLoss, /*within=*/true);
    const double cost = chi2 + noise_log_determinant(prep);
    const auto same = std::find_if(minima.begin(), minima.end(), [&](const Minimum& m) { return same_minimum(m.x, x); });
    if (same == minima.end()) minima.push_back({x, chi2, cost, converged});
    else if (cost < same->cost) *same = {x, chi2, cost, converged || same->converged};
  };
  // The fast path's minimum from the carried start: the one its own refinement would reach (the
  // same start, the same basin). In the urban replay 13 of 14 searches after a poor tracked fit
  // returned it (chi-square the same within 0.4), and refining the carried start again was a
  // third of their cost.
  if (known_minimum) keep(prep.tracked_minimum, true);
  for (const auto& pm : poses) {
    StateVec x = pm.x;
    add_odometry_remainder(&prep, x);
    if (dim > 3) x = refine_with_nuisance(prep, x, options_.huber_threshold, &res.evaluations);
    x[2] = wrap_pi(x[2]);
    if (!x.allFinite() || x.head<2>().norm() < options_.min_range_m) continue;
    keep(x, pm.converged);
  }
  if (minima.empty()) {
    res.status = Status::not_converged;
    res.message = "every start diverged or ended closer than min_range_m";
    return res;
  }
  std::sort(minima.begin(), minima.end(), [](const Minimum& a, const Minimum& b) {
    if (a.converged != b.converged) return a.converged;
    return a.cost < b.cost;
  });
  const Minimum& best = minima.front();
  res.state.position = best.x.head<2>();
  res.state.heading = best.x[2];
  res.chi2 = best.chi2;
  res.cost = best.cost;
  for (std::size_t i = 1; i < minima.size(); ++i) {
    const auto& m = minima[i];
    if (m.converged && m.cost - best.cost < options_.ambiguity_delta_chi2 &&
        (m.x.head<2>() - best.x.head<2>()).norm() > options_.ambiguity_separation_m)
      res.alternatives.push_back({m.x.head<2>(), m.x[2]});
  }
  add_odometry_remainder(&prep, best.x);
  res.nuisance = nuisance_at(problem, prep, best.x);
  if (!report_information(prep, information(prep, best.x), &res)) return res;
  if (!best.converged) {
    res.status = Status::not_converged;
    res.message = "Levenberg-Marquardt stopped at its evaluation limit";
  } else if (!res.alternatives.empty()) {
    res.status = Status::ambiguous;
    res.message = std::to_string(res.alternatives.size() + 1) + " minima fit within the ambiguity threshold";
  } else {
    res.status = Status::ok;
  }
  return res;
}

}  // namespace v2vlp
