#pragma once
// Simulated GNSS receiver, for the `gnss_diff` baseline only (issue 6): a first-order
// Gauss-Markov error per axis (east, north) on the vehicle centre. The error is correlated
// over the correlation time tau, as multipath and atmospheric errors of a real receiver are:
// averaging fixes over less than tau does not remove it.
//
// Exact discretisation over any step dt: e(t + dt) = phi e(t) + w, phi = exp(-dt / tau),
// w ~ N(0, sigma^2 (1 - phi^2)), so the stationary standard deviation stays sigma at every
// step length and the autocorrelation at lag dt is phi. The first error is drawn from the
// stationary distribution N(0, sigma^2): no warm-up transient.

#include <Eigen/Core>

#include "v2vlp/localization/noise.hpp"

namespace v2vlp::sim_bridge {

struct GnssNoiseParams {
  double sigma_m = 1.5;              // stationary standard deviation per axis [m] (issue 6)
  double correlation_time_s = 10.0;  // tau [s] (issue 6)
  // Throws std::invalid_argument naming the field: sigma_m finite and >= 0 (0: a perfect
  // receiver, for tests), correlation_time_s finite and > 0.
  void validate() const;
};

class GaussMarkovGnss {
 public:
  // Validates the parameters (std::invalid_argument naming the field) and draws the initial
  // error from the stationary distribution with `rng`.
  GaussMarkovGnss(const GnssNoiseParams& params, Rng& rng);

  // Advances the error by dt [s] (>= 0 and finite, else std::invalid_argument naming dt_s) and
  // returns the new error (east, north) [m]. dt = 0 returns the current error unchanged.
  const Eigen::Vector2d& advance(double dt_s, Rng& rng);
  // A fix of the true position after advancing by dt: true position + error.
  Eigen::Vector2d fix(const Eigen::Vector2d& true_position, double dt_s, Rng& rng);

  const Eigen::Vector2d& error_m() const { return error_; }
  const GnssNoiseParams& params() const { return params_; }
  // Autocorrelation of each axis at lag dt: exp(-dt / tau).
  double autocorrelation(double dt_s) const;

 private:
  GnssNoiseParams params_;
  Eigen::Vector2d error_;
};

}  // namespace v2vlp::sim_bridge
