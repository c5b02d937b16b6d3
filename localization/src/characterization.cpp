#include "v2vlp/localization/characterization.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"

namespace v2vlp {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FitResult failed(FitResult r, FitStatus status, std::string message) {
  r.status = status;
  r.message = std::move(message);
  return r;
}

// Empty when the value is acceptable, else the reason.
std::string check_finite(double v) { return std::isfinite(v) ? "" : "not finite"; }
std::string check_positive(double v) { return std::isfinite(v) && v > 0.0 ? "" : "must be finite and > 0"; }
std::string check_angle(double v) {
  return std::isfinite(v) && std::abs(v) < kPi / 2.0 ? "" : "must be finite and inside (-pi/2, pi/2)";
}

// "sample 3: field 'rss_w': not finite", or "" when every check passed.
template <class... Checks>
std::string first_problem(std::size_t index, Checks... checks) {
  std::string out;
  const auto visit = [&](const char* field, const std::string& reason) {
    if (out.empty() && !reason.empty())
      out = "sample " + std::to_string(index) + ": field '" + field + "': " + reason;
  };
  (visit(checks.first, checks.second), ...);
  return out;
}

// The model's angular shape cos^m(phi) cos(theta), from the one Channel model. The scale K and
// the FoV do not matter here (the sample checks keep |theta| < pi/2, the widest FoV).
double angular_shape(double m, double irradiance, double incidence) {
  return Channel::from_constants(1.0, m, 0.0, kPi / 2.0).angular_gain(irradiance, incidence);
}

}  // namespace

const char* to_string(FitStatus status) {
  switch (status) {
    case FitStatus::ok: return "ok";
    case FitStatus::not_enough_samples: return "not_enough_samples";
    case FitStatus::degenerate_geometry: return "degenerate_geometry";
    case FitStatus::nonphysical: return "nonphysical";
    case FitStatus::invalid: return "invalid";
  }
  return "unknown";
}

FitResult fit_lambertian_order(const std::vector<OrderSample>& samples, const OrderFitOptions& options) {
  FitResult r;
  const std::size_t n = samples.size();
  r.fitted_w.assign(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = samples[i];
    auto problem = first_problem(i, std::pair{"irradiance_rad", check_angle(s.irradiance_rad)},
                                 std::pair{"incidence_rad", check_angle(s.incidence_rad)},
                                 std::pair{"rss_w", check_finite(s.rss_w)},
                                 std::pair{"noise_w", check_finite(s.noise_w)});
    if (!problem.empty()) return failed(std::move(r), FitStatus::invalid, std::move(problem));
  }
  if (n < 2) return failed(std::move(r), FitStatus::not_enough_samples, "an order fit needs at least two samples");

  // Series, in order of first appearance, and which of them span more than one angle.
  std::map<std::string, std::size_t> series_index;
  std::vector<std::size_t> series_of(n);
  std::vector<double> log_cos(n), lc_min, lc_max;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [it, inserted] = series_index.emplace(samples[i].series, series_index.size());
    series_of[i] = it->second;
    log_cos[i] = std::log(std::cos(samples[i].irradiance_rad));
    if (inserted) {
      lc_min.push_back(log_cos[i]);
      lc_max.push_back(log_cos[i]);
    }
    lc_min[it->second] = std::min(lc_min[it->second], log_cos[i]);
    lc_max[it->second] = std::max(lc_max[it->second], log_cos[i]);
  }
  // Informative series renumbered 0..S-1; -1 for those left out.
  std::vector<int> fit_series(lc_min.size(), -1);
  int n_series = 0;
  for (std::size_t g = 0; g < lc_min.size(); ++g)
    if (lc_max[g] - lc_min[g] > options.min_log_cos_spread) fit_series[g] = n_series++;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < n; ++i)
    if (fit_series[series_of[i]] >= 0) used.push_back(i);
  const std::size_t left_out = lc_min.size() - static_cast<std::size_t>(n_series);
  if (n_series == 0)
    return failed(std::move(r), FitStatus::degenerate_geometry,
                  "every series has a single irradiance angle (+phi and -phi count as one: same cosine)");

  const auto signal = [&](std::size_t i) { return samples[i].rss_w - samples[i].noise_w; };

  // Start: log-linear least squares with one intercept per series. Centering within each
  // series removes the intercepts (Frisch-Waugh), leaving a one-parameter slope.
  std::vector<double> sum_x(n_series, 0.0), sum_z(n_series, 0.0), count(n_series, 0.0);
  std::vector<std::size_t> positive;
  for (std::size_t i : used) {
    if (!(signal(i) > 0.0)) continue;
    positive.push_back(i);
    const int g = fit_series[series_of[i]];
    sum_x[g] += log_cos[i];
    sum_z[g] += std::log(signal(i)) - std::log(std::cos(samples[i].incidence_rad));
    count[g] += 1.0;
  }
  double sxz = 0.0, sxx = 0.0, spread = 0.0;
  for (std::size_t i : positive) {
    const int g = fit_series[series_of[i]];
    const double dx = log_cos[i] - sum_x[g] / count[g];
    const double dz = std::log(signal(i)) - std::log(std::cos(samples[i].incidence_rad)) - sum_z[g] / count[g];
    sxz += dx * dz;
    sxx += dx * dx;
    spread = std::max(spread, std::abs(dx));
  }
  // spread is the largest deviation from a series mean: half the spread of two angles.
  if (!(spread > options.min_log_cos_spread / 2.0))
    return failed(std::move(r), FitStatus::not_enough_samples,
                  "fewer than two readings above the noise offset at distinct angles in one series");
  double m = sxz / sxx;
  if (!(m > 0.0) || !std::isfinite(m)) {
    r.estimate = m;
    return failed(std::move(r), FitStatus::nonphysical,
                  "the readings do not fall with the irradiance angle (log-linear slope m = " + std::to_string(m) + ")");
  }

  // Refinement: Gauss-Newton on r_i = y_i - C_s g_i(m) over p = (m, C_0..C_{S-1}), started from
  // the log-linear m and the linear-optimal C_s for it; steps are halved until the sum of
  // squares falls and m stays positive.
  const Eigen::Index rows = static_cast<Eigen::Index>(used.size());
  const Eigen::Index cols = 1 + n_series;
  Eigen::VectorXd y(rows), lc(rows);
  Eigen::VectorXi grp(rows);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const std::size_t i = used[static_cast<std::size_t>(k)];
    y(k) = signal(i);
    lc(k) = log_cos[i];
    grp(k) = fit_series[series_of[i]];
  }
  const auto shapes = [&](double order) {
    Eigen::VectorXd g(rows);
    for (Eigen::Index k = 0; k < rows; ++k) {
      const auto& s = samples[used[static_cast<std::size_t>(k)]];
      g(k) = angular_shape(order, s.irradiance_rad, s.incidence_rad);
    }
    return g;
  };
  Eigen::VectorXd c(n_series);
  {
    const Eigen::VectorXd g = shapes(m);
    Eigen::VectorXd gy = Eigen::VectorXd::Zero(n_series), gg = Eigen::VectorXd::Zero(n_series);
    for (Eigen::Index k = 0; k < rows; ++k) {
      gy(grp(k)) += g(k) * y(k);
      gg(grp(k)) += g(k) * g(k);
    }
    c = gy.cwiseQuotient(gg);
  }
  const auto residuals = [&](const Eigen::VectorXd& scale, const Eigen::VectorXd& g) {
    Eigen::VectorXd res(rows);
    for (Eigen::Index k = 0; k < rows; ++k) res(k) = y(k) - scale(grp(k)) * g(k);
    return res;
  };
  const auto jacobian = [&](const Eigen::VectorXd& scale, const Eigen::VectorXd& g) {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(rows, cols);
    for (Eigen::Index k = 0; k < rows; ++k) {
      j(k, 0) = -scale(grp(k)) * g(k) * lc(k);
      j(k, 1 + grp(k)) = -g(k);
    }
    return j;
  };

  Eigen::VectorXd g = shapes(m);
  Eigen::VectorXd res = residuals(c, g);
  double ss = res.squaredNorm();
  // 60 halvings take a step below 1e-18 of itself: past that, no step lowers the sum.
  constexpr int kMaxHalvings = 60;
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    const Eigen::MatrixXd j = jacobian(c, g);
    const Eigen::VectorXd step = j.colPivHouseholderQr().solve(-res);
    if (!step.allFinite()) break;
    double accepted_dm = std::numeric_limits<double>::quiet_NaN();
    double t = 1.0;
    for (int halving = 0; halving < kMaxHalvings; ++halving, t /= 2.0) {
      const double m_try = m + t * step(0);
      if (!(m_try > 0.0)) continue;
      const Eigen::VectorXd c_try = c + t * step.tail(n_series);
      const Eigen::VectorXd g_try = shapes(m_try);
      const Eigen::VectorXd res_try = residuals(c_try, g_try);
      const double ss_try = res_try.squaredNorm();
      if (ss_try <= ss) {
        accepted_dm = t * step(0);
        m = m_try;
        c = c_try;
        g = g_try;
        res = res_try;
        ss = ss_try;
        break;
      }
    }
    // Stop at convergence, or when no step along the Gauss-Newton direction helps (rounding).
    if (!(std::abs(accepted_dm) > options.relative_step_tolerance * m)) break;
  }

  r.status = FitStatus::ok;
  r.estimate = m;
  r.samples = used.size();
  r.groups = static_cast<std::size_t>(n_series);
  r.rms_residual_w = std::sqrt(ss / static_cast<double>(rows));
  double rel = 0.0;
  for (Eigen::Index k = 0; k < rows; ++k) {
    const std::size_t i = used[static_cast<std::size_t>(k)];
    const double model = c(grp(k)) * g(k);
    r.fitted_w[i] = model + samples[i].noise_w;
    rel += model != 0.0 ? (res(k) / model) * (res(k) / model) : 0.0;
  }
  r.rms_relative_residual = std::sqrt(rel / static_cast<double>(rows));
  if (rows > cols) {
    const Eigen::MatrixXd j = jacobian(c, g);
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(cols, 0);
    const double var = ss / static_cast<double>(rows - cols) * jtj.ldlt().solve(e0)(0);
    r.std_error = var >= 0.0 ? std::sqrt(var) : kNaN;
  }
  if (left_out > 0)
    r.message = std::to_string(left_out) + " series with a single irradiance angle left out";
  return r;
}

FitResult fit_area_gain(const std::vector<GainSample>& samples, double lambertian_order) {
  FitResult r;
  const std::size_t n = samples.size();
  r.fitted_w.assign(n, kNaN);
  if (!(std::isfinite(lambertian_order) && lambertian_order > 0.0))
    return failed(std::move(r), FitStatus::invalid, "lambertian_order must be finite and > 0");
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = samples[i];
    auto problem = first_problem(i, std::pair{"distance_m", check_positive(s.distance_m)},
                                 std::pair{"irradiance_rad", check_angle(s.irradiance_rad)},
                                 std::pair{"incidence_rad", check_angle(s.incidence_rad)},
                                 std::pair{"rss_w", check_finite(s.rss_w)},
                                 std::pair{"tx_power_w", check_positive(s.tx_power_w)},
                                 std::pair{"noise_w", check_finite(s.noise_w)});
    if (!problem.empty()) return failed(std::move(r), FitStatus::invalid, std::move(problem));
  }
  if (n == 0) return failed(std::move(r), FitStatus::not_enough_samples, "no gain samples");

  // x_i: the model reading above N for A g = 1, from the one Channel model.
  const Eigen::Index rows = static_cast<Eigen::Index>(n);
  Eigen::VectorXd x(rows), y(rows);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const auto& s = samples[static_cast<std::size_t>(k)];
    Emitter led;
    led.power_w = s.tx_power_w;
    led.lambertian_order = lambertian_order;
    Detector unit;
    unit.area_m2 = 1.0;
    unit.gain = 1.0;
    unit.noise_w = 0.0;
    LinkAngles angles;
    angles.irradiance = s.irradiance_rad;
    angles.incidence = s.incidence_rad;
    x(k) = Channel(led, unit).received_power(s.distance_m, angles).value_or(0.0);
    y(k) = s.rss_w - s.noise_w;
  }
  const double sxx = x.squaredNorm();
  if (!(sxx > 0.0) || !std::isfinite(sxx))
    return failed(std::move(r), FitStatus::degenerate_geometry, "the model predicts no light at any sample");
  const double ag = x.dot(y) / sxx;
  r.estimate = ag;
  r.samples = n;
  r.groups = 1;
  if (!(ag > 0.0)) return failed(std::move(r), FitStatus::nonphysical, "the readings do not rise above the noise offset");

  const Eigen::VectorXd res = y - ag * x;
  const double ss = res.squaredNorm();
  r.status = FitStatus::ok;
  r.rms_residual_w = std::sqrt(ss / static_cast<double>(rows));
  r.rms_relative_residual = std::sqrt(res.cwiseQuotient(ag * x).squaredNorm() / static_cast<double>(rows));
  for (Eigen::Index k = 0; k < rows; ++k)
    r.fitted_w[static_cast<std::size_t>(k)] = ag * x(k) + samples[static_cast<std::size_t>(k)].noise_w;
  if (rows > 1) r.std_error = std::sqrt(ss / static_cast<double>(rows - 1) / sxx);
  return r;
}

}  // namespace v2vlp
