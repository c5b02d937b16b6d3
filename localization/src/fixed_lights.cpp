#include "v2vlp/localization/fixed_lights.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/LevenbergMarquardt>

namespace v2vlp {

const char* to_string(FixedLightLocator::Status status) {
  switch (status) {
    case FixedLightLocator::Status::ok: return "ok";
    case FixedLightLocator::Status::degenerate: return "degenerate";
    case FixedLightLocator::Status::not_converged: return "not_converged";
    case FixedLightLocator::Status::no_observations: return "no_observations";
  }
  return "?";
}

std::optional<Eigen::Vector2d> trilaterate_linear(const std::vector<Eigen::Vector2d>& anchors,
                                                  const std::vector<double>& ranges) {
  const std::size_t n = anchors.size();
  if (n < 3 || ranges.size() != n) return std::nullopt;
  // |x - a_i|^2 = r_i^2 minus the same for light 1: 2 (a_i - a_1) . x = r_1^2 - r_i^2 + |a_i|^2 - |a_1|^2.
  Eigen::MatrixXd a(n - 1, 2);
  Eigen::VectorXd b(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    a.row(static_cast<Eigen::Index>(i - 1)) = (anchors[i] - anchors[0]).transpose();
    b[static_cast<Eigen::Index>(i - 1)] =
        0.5 * (ranges[0] * ranges[0] - ranges[i] * ranges[i] + anchors[i].squaredNorm() - anchors[0].squaredNorm());
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  // Collinear anchors leave A with rank 1 (relative to the anchors' spread).
  qr.setThreshold(1e-9);
  if (qr.rank() < 2) return std::nullopt;
  return Eigen::Vector2d(qr.solve(b));
}

FixedLightLocator::FixedLightLocator(std::vector<FixedLight> lights, const Detector& roof, double h,
                                     const ShotThermalParams& noise)
    : FixedLightLocator(std::move(lights), roof, h, noise, Options{}) {}

FixedLightLocator::FixedLightLocator(std::vector<FixedLight> lights, const Detector& roof, double h,
                                     const ShotThermalParams& noise, const Options& options)
    : lights_(std::move(lights)), roof_(roof), height_(h), noise_(noise, roof.area_m2), options_(options) {
  roof.validate();
  if (!std::isfinite(h)) throw std::invalid_argument("FixedLightLocator: detector_height_m must be finite");
  if (options.max_function_evaluations < 1)
    throw std::invalid_argument("FixedLightLocator::Options::max_function_evaluations must be >= 1");
  for (std::size_t i = 0; i < lights_.size(); ++i) {
    const auto& l = lights_[i];
    l.emitter.validate();
    if (!l.position.allFinite()) throw std::invalid_argument("FixedLightLocator: light " + std::to_string(l.light_id) + " position is not finite");
    if (!(l.position.z() > h))
      throw std::invalid_argument("FixedLightLocator: light " + std::to_string(l.light_id) + " is not above the detector");
    if (!index_.emplace(l.light_id, i).second)
      throw std::invalid_argument("FixedLightLocator: duplicate light_id " + std::to_string(l.light_id));
  }
}

const FixedLight* FixedLightLocator::find(std::uint32_t id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? nullptr : &lights_[it->second];
}

std::optional<double> fixed_light_power(const FixedLight& light, const Detector& roof, double detector_height_m,
                                        const Eigen::Vector2d& xy) {
  const double vertical = light.position.z() - detector_height_m;
  if (!(vertical > 0.0)) return std::nullopt;
  const double d = std::sqrt((light.position.head<2>() - xy).squaredNorm() + vertical * vertical);
  const double angle = std::acos(std::min(1.0, vertical / d));
  LinkAngles a;
  a.irradiance = angle;  // the light points straight down, the detector straight up
  a.incidence = angle;
  return Channel(light.emitter, roof).received_power(d, a);
}

std::optional<double> FixedLightLocator::predict(const FixedLight& light, const Eigen::Vector2d& xy) const {
  return fixed_light_power(light, roof_, height_, xy);
}

namespace {
struct Row {
  Eigen::Vector2d xy;
  double vertical, k, m, n, cos_fov, z, sigma;
};

// q = K (H/d)^(m+1) / d^2 = K H^(m+1) d^-(m+3); d ln q / d x = -(m+3) (x - X) / d^2.
double predict_row(const Row& r, const Eigen::Vector2d& x, Eigen::RowVector2d* grad) {
  const Eigen::Vector2d dxy = x - r.xy;
  const double d2 = dxy.squaredNorm() + r.vertical * r.vertical;
  const double c = r.vertical / std::sqrt(d2);
  if (!(c > r.cos_fov)) {
    if (grad) grad->setZero();
    return r.n;
  }
  const double q = r.k * std::pow(c, r.m + 1.0) / d2;
  if (grad) *grad = (-(r.m + 3.0) * q / d2) * dxy.transpose();
  return q + r.n;
}

struct Functor : Eigen::DenseFunctor<double> {
  const std::vector<Row>& rows;
  explicit Functor(const std::vector<Row>& r) : Eigen::DenseFunctor<double>(2, static_cast<int>(r.size())), rows(r) {}
  int operator()(const InputType& x, ValueType& f) const {
    const Eigen::Vector2d p = x;
    for (std::size_t i = 0; i < rows.size(); ++i) f[static_cast<Eigen::Index>(i)] = (predict_row(rows[i], p, nullptr) - rows[i].z) / rows[i].sigma;
    return 0;
  }
  int df(const InputType& x, JacobianType& j) const {
    const Eigen::Vector2d p = x;
    Eigen::RowVector2d g;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      predict_row(rows[i], p, &g);
      j.row(static_cast<Eigen::Index>(i)) = g / rows[i].sigma;
    }
    return 0;
  }
};
}  // namespace

FixedLightLocator::Result FixedLightLocator::locate(const std::vector<FixedLightReading>& readings) const {
  Result res;
  std::vector<Row> rows;
  std::vector<Eigen::Vector2d> anchors;
  std::vector<double> ranges;
  int unknown = 0, dark = 0;
  for (const auto& rd : readings) {
    const FixedLight* l = find(rd.light_id);
    if (!l) {
      ++unknown;
      continue;
    }
    const Channel ch(l->emitter, roof_);
    const double q = rd.rss_w - ch.noise_w();
    if (!std::isfinite(rd.rss_w) || !(q > 0.0)) {
      ++dark;
      continue;
    }
    Row r;
    r.xy = l->position.head<2>();
    r.vertical = l->position.z() - height_;
    r.k = ch.k();
    r.m = ch.lambertian_order();
    r.n = ch.noise_w();
    r.cos_fov = std::cos(ch.fov_rad());
    r.z = rd.rss_w;
    r.sigma = noise_.sigma_w(q);
    rows.push_back(r);
    // Range from the reading: d^(m+3) = K H^(m+1) / q, horizontal part sqrt(d^2 - H^2).
    const double d = std::pow(r.k * std::pow(r.vertical, r.m + 1.0) / q, 1.0 / (r.m + 3.0));
    anchors.push_back(r.xy);
    ranges.push_back(std::sqrt(std::max(0.0, d * d - r.vertical * r.vertical)));
  }
  res.lights_used = static_cast<int>(rows.size());
  if (rows.empty()) {
    res.message = std::to_string(unknown) + " readings of unknown lights, " + std::to_string(dark) + " at or below the noise offset";
    return res;
  }
  const auto start = trilaterate_linear(anchors, ranges);
  if (!start) {
    res.status = Status::degenerate;
    res.message = rows.size() < 3 ? "fewer than three lights in view" : "the lights in view are collinear: mirror ambiguity";
    return res;
  }
  res.linear_start = *start;
  Functor f(rows);
  Eigen::LevenbergMarquardt<Functor> lm(f);
  lm.setMaxfev(options_.max_function_evaluations);
  lm.setXtol(1e-10);
  lm.setFtol(1e-10);
  Eigen::VectorXd x = *start;
  const auto status = lm.minimize(x);
  res.position = x;
  Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
  Eigen::RowVector2d g;
  for (const auto& r : rows) {
    const double e = (predict_row(r, res.position, &g) - r.z) / r.sigma;
    res.chi2 += e * e;
    h += (g / r.sigma).transpose() * (g / r.sigma);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(h);
  if (!(es.eigenvalues().minCoeff() > 1e-10 * es.eigenvalues().maxCoeff())) {
    res.status = Status::degenerate;
    res.message = "the readings do not determine the position (singular information)";
    return res;
  }
  res.covariance = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  if (status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation ||
      status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters) {
    res.status = Status::not_converged;
    res.message = "Levenberg-Marquardt stopped at its evaluation limit";
  } else {
    res.status = Status::ok;
  }
  return res;
}

}  // namespace v2vlp
