#include "v2vlp/localization/window_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "v2vlp/localization/angles.hpp"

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
  struct Row {
    Eigen::Vector2d led_in_nb_ref;  // LED position in the neighbour's reference-time body frame
    double led_yaw_in_nb_ref;       // LED boresight yaw in that frame
    Eigen::Matrix2d ego_rot_t;      // R(-eps_k): ego reference frame -> ego frame at t_k
    Eigen::Vector2d ego_pos;        // ego centre at t_k in the ego reference frame
    double ego_yaw;                 // eps_k
    Eigen::Vector2d led_dir_in_nb_ref;  // unit boresight of the LED in that frame
    Eigen::Vector2d pd_mount;
    double pd_yaw;
    Eigen::Vector2d pd_dir;             // unit boresight of the photodiode, ego body frame
    double k, m, n, fov, cos_fov;
    double z, sigma;
  };
  std::vector<Row> rows;
  bool has_prior = false;
  double prior_mean = 0.0, prior_sigma = 0.0;
};

namespace {

constexpr double kHalfPi = kPi / 2;

Eigen::Matrix2d rot(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

// The state's rotation, computed once per evaluation rather than once per reading.
struct StateTrig {
  Eigen::Vector3d x;
  Eigen::Matrix2d r_psi;
  explicit StateTrig(const Eigen::Vector3d& s) : x(s), r_psi(rot(s[2])) {}
};

// Predicted reading of one row at a state, and optionally its gradient. Angles are handled as
// dot and cross products (cos and sin of phi and theta) so that a reading costs one pow and no
// other transcendental. Outside the admissible angles the model gives the noise offset N and a
// zero gradient.
double predict_row(const WindowEstimator::Prepared::Row& r, const StateTrig& st, Eigen::RowVector3d* grad) {
  const Eigen::Vector2d led_rot = st.r_psi * r.led_in_nb_ref;
  const Eigen::Vector2d v = r.ego_rot_t * (st.x.head<2>() + led_rot - r.ego_pos) - r.pd_mount;  // PD -> LED at t_k
  const Eigen::Vector2d led_dir = r.ego_rot_t * (st.r_psi * r.led_dir_in_nb_ref);
  const double d2 = v.squaredNorm();
  const double d = std::sqrt(d2);
  // theta: from the photodiode's boresight to v; phi: from the LED's boresight to -v.
  const double c_th = r.pd_dir.dot(v) / d, s_th = (r.pd_dir.x() * v.y() - r.pd_dir.y() * v.x()) / d;
  const double c_ph = -led_dir.dot(v) / d, s_ph = (led_dir.y() * v.x() - led_dir.x() * v.y()) / d;
  if (!(d2 > 0.0) || !(c_ph > 0.0) || !(c_th > r.cos_fov)) {
    if (grad) grad->setZero();
    return r.n;
  }
  const double q = r.k * std::pow(c_ph, r.m) * c_th / d2;
  if (grad) {
    // d ln q / d bearing = -m tan(phi) - tan(theta); d ln q / d led_yaw = m tan(phi);
    // d ln q / d v (through the range) = -2 v / d^2; d bearing / d v = (-v_y, v_x) / d^2.
    const double tp = s_ph / c_ph, tt = s_th / c_th;
    const Eigen::Vector2d dbearing(-v.y() / d2, v.x() / d2);
    const Eigen::RowVector2d dq_dv = q * ((-r.m * tp - tt) * dbearing - 2.0 * v / d2).transpose();
    const Eigen::Vector2d dv_dpsi = r.ego_rot_t * Eigen::Vector2d(-led_rot.y(), led_rot.x());
    grad->head<2>() = dq_dv * r.ego_rot_t;
    (*grad)[2] = dq_dv * dv_dpsi + q * r.m * tp;
  }
  return q + r.n;
}

// Residuals for Eigen's LM: normalised readings through a Huber loss (as the square root of
// twice the loss, so that a least-squares solver minimises the robust cost), and the prior.
struct WindowFunctor : Eigen::DenseFunctor<double> {
  const WindowEstimator::Prepared& p;
  double huber;
  WindowFunctor(const WindowEstimator::Prepared& prep, double huber_threshold)
      : Eigen::DenseFunctor<double>(3, static_cast<int>(prep.rows.size()) + (prep.has_prior ? 1 : 0)),
        p(prep), huber(huber_threshold) {}

  // Huber: rho(r) = r^2/2 (|r| <= k), k|r| - k^2/2 beyond; residual sign(r) sqrt(2 rho).
  void robust(double r, double* out, double* scale) const {
    const double a = std::abs(r);
    if (a <= huber) {
      *out = r;
      *scale = 1.0;
    } else {
      const double t = std::sqrt(2.0 * huber * a - huber * huber);
      *out = std::copysign(t, r);
      *scale = huber / t;
    }
  }

  int operator()(const InputType& xd, ValueType& f) const {
    const Eigen::Vector3d x = xd;
    const StateTrig st(x);
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
      const auto& r = p.rows[i];
      double s;
      robust((predict_row(r, st, nullptr) - r.z) / r.sigma, &f[static_cast<Eigen::Index>(i)], &s);
    }
    if (p.has_prior) f[static_cast<Eigen::Index>(p.rows.size())] = wrap_pi(x[2] - p.prior_mean) / p.prior_sigma;
    return 0;
  }

  int df(const InputType& xd, JacobianType& j) const {
    const Eigen::Vector3d x = xd;
    const StateTrig st(x);
    Eigen::RowVector3d g;
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
      const auto& r = p.rows[i];
      double out, s;
      robust((predict_row(r, st, &g) - r.z) / r.sigma, &out, &s);
      j.row(static_cast<Eigen::Index>(i)) = g * (s / r.sigma);
    }
    if (p.has_prior) j.row(static_cast<Eigen::Index>(p.rows.size())) << 0.0, 0.0, 1.0 / p.prior_sigma;
    return 0;
  }
};

// Information matrix J^T J of the normalised (non-robust) residuals at x, and their chi-square.
Eigen::Matrix3d information(const WindowEstimator::Prepared& p, const Eigen::Vector3d& x, double* chi2) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double c = 0.0;
  Eigen::RowVector3d g;
  const StateTrig st(x);
  for (const auto& r : p.rows) {
    const double res = (predict_row(r, st, &g) - r.z) / r.sigma;
    c += res * res;
    const Eigen::RowVector3d gn = g / r.sigma;
    h += gn.transpose() * gn;
  }
  if (p.has_prior) {
    const double res = wrap_pi(x[2] - p.prior_mean) / p.prior_sigma;
    c += res * res;
    h(2, 2) += 1.0 / (p.prior_sigma * p.prior_sigma);
  }
  if (chi2) *chi2 = c;
  return h;
}

// Inverse of a symmetric information matrix, or nullopt when it is (numerically) singular. The
// test is on the matrix scaled to unit diagonal, so that metres and radians compare: its
// smallest eigenvalue is 1 for independent directions and 0 when one direction is a combination
// of the others. Below 1e-10 the weakest combination is known 1e5 times worse than the axes
// suggest: no fix at all.
std::optional<Eigen::Matrix3d> invert_information(const Eigen::Matrix3d& h) {
  const Eigen::Vector3d diag = h.diagonal();
  if (!(diag.minCoeff() > 0.0) || !h.allFinite()) return std::nullopt;
  const Eigen::Vector3d s = diag.cwiseSqrt().cwiseInverse();
  const Eigen::Matrix3d normalised = s.asDiagonal() * h * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(normalised);
  if (!(es.eigenvalues().minCoeff() > 1e-10)) return std::nullopt;
  const Eigen::Matrix3d inv_n = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return Eigen::Matrix3d(s.asDiagonal() * inv_n * s.asDiagonal());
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
  if (ego.detectors.empty()) throw std::invalid_argument("WindowEstimator: the ego vehicle has no detectors");
  for (const auto& d : ego.detectors) {
    d.detector.validate();
    if (find_detector(d.detector_id))
      throw std::invalid_argument("WindowEstimator: duplicate detector_id " + std::to_string(d.detector_id));
    detectors_.push_back(DetectorModel{d, ShotThermalNoise(noise, d.detector.area_m2)});
  }
}

const WindowEstimator::DetectorModel* WindowEstimator::find_detector(std::uint32_t id) const {
  for (const auto& d : detectors_)
    if (d.mounted.detector_id == id) return &d;
  return nullptr;
}

WindowEstimator::Prepared WindowEstimator::prepare(const WindowProblem& problem, std::string* why_empty) const {
  Prepared p;
  if (!problem.neighbour || !problem.ego_motion || !problem.neighbour_motion) {
    *why_empty = "window problem without neighbour configuration or motion";
    return p;
  }
  int unknown = 0, saturated = 0, bad = 0;
  // Readings of one instant share both vehicles' poses, and readings of one (LED, detector)
  // pair share the channel constants: compute each once.
  struct PairConstants {
    std::uint32_t led, det;
    double k, m, n, fov, cos_fov;
  };
  std::vector<PairConstants> pairs;
  double pose_time = std::numeric_limits<double>::quiet_NaN();
  Pose2 nb, eg;
  p.rows.reserve(problem.observations.size());
  for (const auto& o : problem.observations) {
    const DetectorModel* det = find_detector(o.detector_id);
    const MountedEmitter* led = problem.neighbour->find_emitter(o.led_id);
    if (!det || !led) {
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
    auto pc = std::find_if(pairs.begin(), pairs.end(), [&](const PairConstants& c) { return c.led == o.led_id && c.det == o.detector_id; });
    if (pc == pairs.end()) {
      const Channel ch(led->emitter, det->mounted.detector);
      pairs.push_back({o.led_id, o.detector_id, ch.k(), ch.lambertian_order(), ch.noise_w(), ch.fov_rad(), std::cos(ch.fov_rad())});
      pc = pairs.end() - 1;
    }
    if (!(o.time_s == pose_time)) {
      pose_time = o.time_s;
      nb = problem.neighbour_motion->relative_pose(o.time_s);
      eg = problem.ego_motion->relative_pose(o.time_s);
    }
    Prepared::Row r;
    r.led_in_nb_ref = nb.to_world(led->mount);
    r.led_yaw_in_nb_ref = nb.yaw + led->boresight_rad;
    r.ego_rot_t = rot(-eg.yaw);
    r.ego_pos = eg.position;
    r.ego_yaw = eg.yaw;
    r.led_dir_in_nb_ref = Eigen::Vector2d(std::cos(r.led_yaw_in_nb_ref), std::sin(r.led_yaw_in_nb_ref));
    r.pd_mount = det->mounted.mount;
    r.pd_yaw = det->mounted.boresight_rad;
    r.pd_dir = Eigen::Vector2d(std::cos(r.pd_yaw), std::sin(r.pd_yaw));
    r.k = pc->k;
    r.m = pc->m;
    r.n = pc->n;
    r.fov = pc->fov;
    r.cos_fov = pc->cos_fov;
    r.z = o.rss_w;
    r.sigma = det->noise.sigma_w(std::max(0.0, o.rss_w - r.n));
    p.rows.push_back(r);
  }
  if (std::isfinite(problem.heading_prior_sigma) && problem.heading_prior_sigma > 0.0 &&
      std::isfinite(problem.heading_prior_mean)) {
    p.has_prior = true;
    p.prior_mean = problem.heading_prior_mean;
    p.prior_sigma = problem.heading_prior_sigma;
  }
  if (p.rows.empty())
    *why_empty = "no usable readings (" + std::to_string(unknown) + " unknown ids, " + std::to_string(saturated) +
                 " saturated, " + std::to_string(bad) + " non-finite)";
  return p;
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
        const double led_yaw = psi + r->led_yaw_in_nb_ref - r->ego_yaw;
        const double phi = wrap_pi(bearing + kPi - led_yaw), theta = wrap_pi(bearing - r->pd_yaw);
        if (!(std::abs(phi) < kHalfPi)) continue;
        const double range = std::sqrt(r->k * std::pow(std::cos(phi), r->m) * std::cos(theta) / q);
        const Eigen::Vector2d led_t = r->pd_mount + range * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        const Eigen::Vector2d led_ref = r->ego_pos + rot(r->ego_yaw) * led_t;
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
  const Prepared p = prepare(one, &why);
  if (p.rows.empty()) return std::numeric_limits<double>::quiet_NaN();
  return predict_row(p.rows.front(), StateTrig(Eigen::Vector3d(state.position.x(), state.position.y(), state.heading)), nullptr);
}

Eigen::Matrix3d WindowEstimator::crlb(const WindowProblem& problem, const RelativeState& truth) const {
  std::string why;
  Prepared p = prepare(problem, &why);
  const Eigen::Vector3d x(truth.position.x(), truth.position.y(), truth.heading);
  // The bound uses the noise at the true reading, not at the (noisy) measured one.
  const StateTrig st(x);
  for (auto& r : p.rows) r.z = predict_row(r, st, nullptr);
  const auto inv = invert_information(information(p, x, nullptr));
  return inv ? *inv : Eigen::Matrix3d(Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()).asDiagonal());
}

WindowEstimator::Result WindowEstimator::estimate(const WindowProblem& problem, const std::vector<RelativeState>& starts_in) const {
  Result res;
  const Prepared prep = prepare(problem, &res.message);
  if (prep.rows.empty()) {
    res.status = Status::no_observations;
    return res;
  }
  res.observations_used = static_cast<int>(prep.rows.size());
  res.degrees_of_freedom = static_cast<int>(prep.rows.size()) + (prep.has_prior ? 1 : 0) - 3;
  std::vector<RelativeState> starts = starts_in;
  if (starts.empty()) {
    // Screen the fan by its chi-square and refine only the most promising starts: a start in a
    // basin already fits better than one where half the readings are predicted dark.
    starts = default_starts(problem, prep);
    std::vector<std::pair<double, RelativeState>> scored;
    for (const auto& st : starts) {
      double chi2 = 0.0;
      information(prep, Eigen::Vector3d(st.position.x(), st.position.y(), st.heading), &chi2);
      scored.push_back({chi2, st});
    }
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
    Eigen::Vector3d x;
    double chi2;
    bool converged;
  };
  std::vector<Minimum> minima;
  for (const auto& s : starts) {
    WindowFunctor f(prep, options_.huber_threshold);
    Eigen::LevenbergMarquardt<WindowFunctor> lm(f);
    lm.setMaxfev(options_.max_function_evaluations);
    lm.setXtol(1e-10);  // relative step: 1 um at 10 m, far below any noise
    lm.setFtol(1e-10);
    lm.setGtol(1e-14);  // a start in a flat region (no light predicted) stops at once
    Eigen::VectorXd x(3);
    x << s.position.x(), s.position.y(), s.heading;
    const auto status = lm.minimize(x);
    res.evaluations += static_cast<int>(lm.nfev());
    x[2] = wrap_pi(x[2]);
    if (!x.allFinite() || x.head<2>().norm() < options_.min_range_m) continue;
    const bool converged = status != Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation &&
                           status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters;
    double chi2 = 0.0;
    information(prep, x, &chi2);
    // Merge starts that reached the same minimum.
    const auto same = std::find_if(minima.begin(), minima.end(), [&](const Minimum& m) {
      return (m.x.head<2>() - x.head<2>()).norm() < 1e-3 && std::abs(wrap_pi(m.x[2] - x[2])) < 1e-4;
    });
    if (same == minima.end()) minima.push_back({x, chi2, converged});
    else if (chi2 < same->chi2) *same = {x, chi2, converged || same->converged};
  }
  if (minima.empty()) {
    res.status = Status::not_converged;
    res.message = "every start diverged or ended closer than min_range_m";
    return res;
  }
  std::sort(minima.begin(), minima.end(), [](const Minimum& a, const Minimum& b) {
    if (a.converged != b.converged) return a.converged;
    return a.chi2 < b.chi2;
  });
  const Minimum& best = minima.front();
  res.state.position = best.x.head<2>();
  res.state.heading = best.x[2];
  res.chi2 = best.chi2;
  for (std::size_t i = 1; i < minima.size(); ++i) {
    const auto& m = minima[i];
    if (m.converged && m.chi2 - best.chi2 < options_.ambiguity_delta_chi2 &&
        (m.x.head<2>() - best.x.head<2>()).norm() > options_.ambiguity_separation_m)
      res.alternatives.push_back({m.x.head<2>(), m.x[2]});
  }
  const Eigen::Matrix3d h = information(prep, best.x, nullptr);
  {
    // Schur complement of the position block in the information without the prior.
    Eigen::Matrix3d h_light = h;
    if (prep.has_prior) h_light(2, 2) -= 1.0 / (prep.prior_sigma * prep.prior_sigma);
    const Eigen::Matrix2d hpp = h_light.topLeftCorner<2, 2>();
    const Eigen::FullPivLU<Eigen::Matrix2d> lu(hpp);
    if (lu.isInvertible())
      res.heading_information_from_light = std::max(
          0.0, h_light(2, 2) - (h_light.block<1, 2>(2, 0) * lu.solve(h_light.block<2, 1>(0, 2)))(0, 0));
  }
  const auto cov = invert_information(h);
  if (!cov) {
    res.status = Status::degenerate;
    res.message = "the readings do not determine the pose (singular information matrix)";
    return res;
  }
  res.covariance = *cov;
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
