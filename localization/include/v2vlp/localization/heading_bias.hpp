#pragma once
// Learning the relative compass bias of a pair of vehicles from the light.
//
// The compasses give the relative heading c = psi + beta + white noise, with beta the difference
// of the two vehicles' constant biases. A window whose geometry changed (a turn) also measures
// psi from the light alone; c minus that is an observation of beta. Averaged over windows, beta
// becomes known far better than either compass, and the next window's heading prior is
// c - beta_hat with the smaller sigma (DESIGN.md: "An estimator that carries a relative-heading
// bias in its state and learns it from turns beats one that trusts the compasses").
//
// Overlapping windows share readings; feeding each of them would count the same light many
// times. update() therefore accepts at most one window per `min_interval_s` of reference time.
//
// A window whose light knows the heading much less than its prior does (a straight road, a
// queue) is not used either: undoing the prior there multiplies every error of the estimate
// and of its information by i_prior / i_light, and such errors are not random: a fit pulled by
// a biased prior hands that bias back, and the learner locks onto it ever more confidently
// (seen in queues of the urban demo: a learned bias 2.3 deg off at a sigma of 0.5 deg).

namespace v2vlp {

class RelativeHeadingBias {
 public:
  // Undoing the prior then amplifies the estimate's errors at most 4x.
  static constexpr double kMinLightToPriorInformation = 0.25;

  // prior_sigma_rad: the spread of beta before any light (sqrt(2) x one compass's bias sigma).
  // min_interval_s: the window length, so that accepted windows do not overlap.
  // Throws std::invalid_argument unless both are finite and > 0.
  RelativeHeadingBias(double prior_sigma_rad, double min_interval_s);

  double bias_rad() const { return mean_; }
  double sigma_rad() const;

  // One window: the compass relative heading used as its prior (c - bias_rad() at the time, with
  // prior sigma `prior_sigma_used`), the window's estimate psi_hat and the light-only heading
  // information; compass_white_variance: the variance of c's white part (both compasses,
  // smoothed), which the observation of the bias carries beside the light's. Returns true when
  // the observation was used: not for invalid input, a window overlapping the last one used,
  // or i_light below kMinLightToPriorInformation x the prior's information.
  bool update(double reference_time_s, double compass_relative_heading, double prior_sigma_used, double psi_hat,
              double heading_information_from_light, double compass_white_variance = 0.0);

  // The prior for the next window: mean c - beta_hat, sigma sqrt(sigma_beta^2 + white^2).
  double prior_mean(double compass_relative_heading) const;
  double prior_sigma(double compass_white_sigma_rad) const;

 private:
  double mean_ = 0.0;
  double info_;  // 1 / sigma_beta^2
  double min_interval_s_;
  double last_time_ = -1e300;
};

}  // namespace v2vlp
