#include "v2vlp/localization/heading_bias.hpp"

#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {

RelativeHeadingBias::RelativeHeadingBias(double prior_sigma_rad, double min_interval_s) : min_interval_s_(min_interval_s) {
  if (!(std::isfinite(prior_sigma_rad) && prior_sigma_rad > 0.0))
    throw std::invalid_argument("RelativeHeadingBias: prior_sigma_rad must be finite and > 0");
  if (!(std::isfinite(min_interval_s) && min_interval_s > 0.0))
    throw std::invalid_argument("RelativeHeadingBias: min_interval_s must be finite and > 0");
  info_ = 1.0 / (prior_sigma_rad * prior_sigma_rad);
}

double RelativeHeadingBias::sigma_rad() const { return 1.0 / std::sqrt(info_); }

bool RelativeHeadingBias::update(double t, double c, double prior_sigma_used, double psi_hat, double i_light,
                                 double white_var) {
  if (!(std::isfinite(t) && std::isfinite(c) && std::isfinite(psi_hat) && std::isfinite(i_light)) || !(i_light > 0.0) ||
      !(prior_sigma_used > 0.0) || !(std::isfinite(white_var) && white_var >= 0.0) || t < last_time_ + min_interval_s_)
    return false;
  // The window's estimate combined the light (information i_light about psi) with the prior
  // (mean c - mean_, information i_prior); undo the prior to get the light-only psi.
  const double i_prior = 1.0 / (prior_sigma_used * prior_sigma_used);
  if (i_light < kMinLightToPriorInformation * i_prior) return false;
  const double prior_mean_used = wrap_pi(c - mean_);
  const double psi_light = psi_hat + (i_prior / i_light) * angle_diff(prior_mean_used, psi_hat);
  // beta observed = c - psi_light, with variance 1 / i_light + the white noise left in c: after
  // one sharp turn the light knows psi far better than c's white part, which then sets the pace.
  const double beta_obs = angle_diff(psi_light, c);
  const double i_obs = 1.0 / (1.0 / i_light + white_var);
  const double new_info = info_ + i_obs;
  mean_ = wrap_pi(mean_ + (i_obs / new_info) * angle_diff(mean_, beta_obs));
  info_ = new_info;
  last_time_ = t;
  return true;
}

double RelativeHeadingBias::prior_mean(double c) const { return wrap_pi(c - mean_); }

double RelativeHeadingBias::prior_sigma(double white) const { return std::sqrt(1.0 / info_ + white * white); }

}  // namespace v2vlp
