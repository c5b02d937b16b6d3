#include "v2vlp/sim_bridge/gnss.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace v2vlp::sim_bridge {

void GnssNoiseParams::validate() const {
  if (!(std::isfinite(sigma_m) && sigma_m >= 0.0))
    throw std::invalid_argument("gnss.sigma_m must be finite and >= 0, got " + std::to_string(sigma_m));
  if (!(std::isfinite(correlation_time_s) && correlation_time_s > 0.0))
    throw std::invalid_argument("gnss.correlation_time_s must be finite and > 0, got " +
                                std::to_string(correlation_time_s));
}

GaussMarkovGnss::GaussMarkovGnss(const GnssNoiseParams& params, Rng& rng) : params_(params) {
  params_.validate();
  std::normal_distribution<double> n(0.0, 1.0);
  const double e = n(rng);
  const double north = n(rng);
  error_ = params_.sigma_m * Eigen::Vector2d(e, north);
}

double GaussMarkovGnss::autocorrelation(double dt_s) const { return std::exp(-dt_s / params_.correlation_time_s); }

const Eigen::Vector2d& GaussMarkovGnss::advance(double dt_s, Rng& rng) {
  if (!(std::isfinite(dt_s) && dt_s >= 0.0))
    throw std::invalid_argument("GaussMarkovGnss::advance: dt_s must be finite and >= 0, got " + std::to_string(dt_s));
  if (dt_s == 0.0) return error_;
  const double phi = autocorrelation(dt_s);
  // sqrt(1 - phi^2) via expm1 keeps the driving noise exact for dt << tau, where 1 - phi^2
  // would lose digits to cancellation.
  const double drive = params_.sigma_m * std::sqrt(-std::expm1(-2.0 * dt_s / params_.correlation_time_s));
  std::normal_distribution<double> n(0.0, 1.0);
  const double we = n(rng);
  const double wn = n(rng);
  error_ = phi * error_ + drive * Eigen::Vector2d(we, wn);
  return error_;
}

Eigen::Vector2d GaussMarkovGnss::fix(const Eigen::Vector2d& true_position, double dt_s, Rng& rng) {
  return true_position + advance(dt_s, rng);
}

}  // namespace v2vlp::sim_bridge
