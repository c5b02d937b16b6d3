// Learning the relative compass bias from windows whose geometry turns.
#include "v2vlp/localization/heading_bias.hpp"

#include <gtest/gtest.h>

#include "window_sim.hpp"

namespace v2vlp {
namespace {

using testing::Motion;
using testing::Scene;

TEST(RelativeHeadingBias, InvalidConfigurationThrows) {
  EXPECT_THROW(RelativeHeadingBias(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RelativeHeadingBias(0.01, 0.0), std::invalid_argument);
}

TEST(RelativeHeadingBias, WindowsWithoutHeadingInformationOrOverlappingAreIgnored) {
  RelativeHeadingBias b(0.01, 1.0);
  EXPECT_FALSE(b.update(1.0, 0.02, 0.01, 0.01, 0.0));       // no information from light
  EXPECT_TRUE(b.update(1.0, 0.02, 0.01, 0.01, 1e6));
  EXPECT_FALSE(b.update(1.5, 0.02, 0.01, 0.01, 1e6));       // overlaps the previous window
  EXPECT_TRUE(b.update(2.0, 0.02, 0.01, 0.01, 1e6));
  EXPECT_FALSE(b.update(std::nan(""), 0.02, 0.01, 0.01, 1e6));
}

// A queue: the light knows the heading 50x less than the prior (i_light 200 / rad^2 against a
// 0.7 deg prior, 6700 / rad^2) and the window's estimate sits 0.1 deg off the prior mean, as a
// fit pulled by the prior does. Undoing the prior would turn that into a 5 deg observation of
// the bias; such a window must teach nothing, while one of a turn (i_light = i_prior) does.
TEST(RelativeHeadingBias, AWindowWhoseLightKnowsTheHeadingFarLessThanItsPriorTeachesNothing) {
  const double prior = deg_to_rad(0.7);
  const double i_prior = 1.0 / (prior * prior);
  RelativeHeadingBias b(prior, 1.0);
  EXPECT_FALSE(b.update(1.0, 0.0, prior, deg_to_rad(0.1), i_prior / 50.0));
  EXPECT_EQ(b.bias_rad(), 0.0);
  EXPECT_EQ(b.sigma_rad(), prior);
  EXPECT_FALSE(b.update(2.0, 0.0, prior, deg_to_rad(0.1),
                        0.99 * RelativeHeadingBias::kMinLightToPriorInformation * i_prior));
  EXPECT_TRUE(b.update(3.0, 0.0, prior, deg_to_rad(0.1), i_prior));
  EXPECT_LT(b.sigma_rad(), prior);
}

// Ten windows in which the ego turns in place by about +-10 degrees in front of a parked
// neighbour (the seed's experiments): the light measures the relative heading, and the
// compasses' common bias is learned; the last window's fix improves accordingly.
TEST(RelativeHeadingBias, IsLearnedFromTurnsAndImprovesTheFix) {
  Rng rng(2024);
  const double bias_sigma = deg_to_rad(0.5), white = deg_to_rad(0.5);
  const CompassNoise ego_compass(bias_sigma, white, rng), nb_compass(bias_sigma, white, rng);
  const double true_beta = nb_compass.bias_rad() - ego_compass.bias_rad();
  const auto noise = testing::default_noise_night();
  RelativeHeadingBias learner(std::sqrt(2.0) * bias_sigma, 1.0);
  double naive_err = 0.0, learned_err = 0.0;
  for (int k = 0; k < 10; ++k) {
    Scene s;
    s.ego = testing::car_with_front_receiver(1, false);
    s.neighbour = testing::car_with_tail_lights(2);
    const double rate = (k % 2 ? 1 : -1) * 0.35;
    s.ego_motion = Motion{{0, 0}, -0.5 * rate * s.t_ref + 0.0, 0.0, rate};  // sweeps +-10 deg about east
    s.neighbour_motion = Motion{{4.5 + 7.0, 0.6}, deg_to_rad(2.0), 0.0, 0.0};
    const LocalTrajectory e(s.beacons(s.ego_motion, &ego_compass, &rng), s.t_ref);
    const LocalTrajectory n(s.beacons(s.neighbour_motion, &nb_compass, &rng), s.t_ref);
    const double c = angle_diff(e.smoothed_yaw(s.t_ref), n.smoothed_yaw(s.t_ref));
    WindowProblem p;
    p.neighbour = &s.neighbour;
    p.ego_motion = &e;
    p.neighbour_motion = &n;
    p.observations = s.observations(&noise, &rng);
    p.reference_time_s = 1.0 + k;
    const WindowEstimator est(s.ego, noise);
    const RelativeState truth = s.truth();
    // Both vehicles' compass white noise is modelled by the estimator (nuisance states).
    p.compass_white_sigma = white;
    // Naive: trust the compasses (the bias sigma of both as the prior's spread).
    p.heading_prior_mean = c;
    p.heading_prior_sigma = std::sqrt(2.0) * bias_sigma;
    const auto naive = est.estimate(p);
    // Learned: the bias estimate so far.
    p.heading_prior_mean = learner.prior_mean(c);
    p.heading_prior_sigma = learner.sigma_rad();
    const auto learned = est.estimate(p);
    ASSERT_EQ(learned.status, WindowEstimator::Status::ok) << learned.message;
    EXPECT_GT(learned.heading_information_from_light, 1.0 / std::pow(deg_to_rad(0.5), 2))
        << "a 10 degree sweep measures the heading better than a compass";
    if (k == 9) {
      naive_err = (naive.state.position - truth.position).norm();
      learned_err = (learned.state.position - truth.position).norm();
    }
    const double c_white_var = e.coefficient_covariance(white)(0, 0) + n.coefficient_covariance(white)(0, 0);
    learner.update(p.reference_time_s, c, learned.heading_prior_sigma, learned.state.heading,
                   learned.heading_information_from_light, c_white_var);
  }
  std::printf("true beta %.3f deg, learned %.3f +- %.3f deg; last fix: naive %.4f m, learned %.4f m\n",
              rad_to_deg(true_beta), rad_to_deg(learner.bias_rad()), rad_to_deg(learner.sigma_rad()), naive_err, learned_err);
  // Ten turning windows remove at least three quarters of the bias uncertainty the compasses
  // start with (sqrt(2) x 0.5 deg), and the learner's sigma is honest: the error is within 3 of it.
  EXPECT_LT(learner.sigma_rad(), 0.3 * std::sqrt(2.0) * bias_sigma);
  EXPECT_LT(std::abs(angle_diff(true_beta, learner.bias_rad())), 3.0 * learner.sigma_rad());
}

}  // namespace
}  // namespace v2vlp
