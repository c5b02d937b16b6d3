// Forward-model tests of the trajectory reconstruction and the windowed estimator.
#include "v2vlp/localization/window_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "window_sim.hpp"

namespace v2vlp {
namespace {

using testing::Motion;
using testing::Scene;

// Noiseless windows: LM stops at xtol 1e-12 relative; with residuals of exactly zero at the
// truth it lands within ~1e-9 m. The promise is 1e-6 m.
constexpr double kNoiselessWindowTolM = 1e-6;
// Trajectory rebuilt from exact beacons on exact arcs: only rounding, ~1e-12 m over 20 m.
constexpr double kTrajectoryTolM = 1e-9;

// ---- LocalTrajectory ----

TEST(LocalTrajectory, ReproducesAConstantTurnAtAndBetweenBeacons) {
  Scene s;
  s.ego_motion = Motion{{3.0, -2.0}, 0.4, 14.0, 0.25};
  const auto beacons = s.beacons(s.ego_motion);
  const LocalTrajectory tr(beacons, s.t_ref);
  const Pose2 ref = s.ego_motion.at(s.t_ref);
  for (double t = s.t_ref - s.window_s; t <= s.t_ref + 1e-9; t += 0.0037) {
    const Pose2 truth = s.ego_motion.at(t);
    const Pose2 rel = tr.relative_pose(t);
    EXPECT_NEAR((rel.position - ref.to_body(truth.position)).norm(), 0.0, kTrajectoryTolM) << t;
    EXPECT_NEAR(angle_diff(rel.yaw, wrap_pi(truth.yaw - ref.yaw)), 0.0, 1e-12) << t;
  }
  EXPECT_NEAR(tr.relative_pose(s.t_ref).position.norm(), 0.0, 1e-12);
}

TEST(LocalTrajectory, HeadingsAreUnwrappedAcrossPi) {
  Scene s;
  s.ego_motion = Motion{{0, 0}, kPi - 0.1, 10.0, 0.3};  // crosses the +-pi seam mid-window
  const LocalTrajectory tr(s.beacons(s.ego_motion), s.t_ref);
  const Pose2 ref = s.ego_motion.at(s.t_ref);
  for (double t = s.t_ref - s.window_s; t <= s.t_ref; t += 0.01)
    EXPECT_NEAR((tr.relative_pose(t).position - ref.to_body(s.ego_motion.at(t).position)).norm(), 0.0, kTrajectoryTolM);
}

TEST(LocalTrajectory, BeaconsBunchedInTimeGetTheLeastSquaresFitTheyResolve) {
  // Three beacons within 2 ns: the quadratic's normal equations are singular to ~1e-23 of their
  // scale, below the Cholesky inverse's pivot floor. The pseudo-inverse drops the term the times
  // cannot resolve: the fit is the least-squares line through the readings 0.30, 0.31, 0.29 rad
  // (0.305 at the first, 0.295 at the last), where the quadratic through all three would give
  // 0.29 at the last. Every displacement is turned by the smoothed heading there.
  std::vector<BeaconSample> beacons(3);
  const double yaws[3] = {0.30, 0.31, 0.29};
  for (int i = 0; i < 3; ++i) {
    beacons[i].time_s = 5.0 + 1e-9 * i;
    beacons[i].yaw = yaws[i];
    beacons[i].displacement = Eigen::Vector2d(1e-8, 0.0);  // 10 m/s for 1 ns
  }
  const LocalTrajectory tr(beacons, beacons.back().time_s);
  ASSERT_TRUE(tr.heading_coefficients().allFinite());
  // Rounding of a fit over times 1e-9 apart at t = 5 s: ~1e-16 / 1e-9 of the slope's 5e6 rad/s.
  constexpr double kBunchedYawTol = 1e-6;
  EXPECT_NEAR(tr.smoothed_yaw(beacons.front().time_s), 0.305, kBunchedYawTol);
  EXPECT_NEAR(tr.smoothed_yaw(beacons.back().time_s), 0.295, kBunchedYawTol);
  EXPECT_TRUE(tr.relative_pose(beacons.front().time_s).position.allFinite());
  EXPECT_TRUE(tr.coefficient_covariance(0.01).allFinite());
}

TEST(LocalTrajectory, SmoothingAveragesCompassWhiteNoise) {
  Scene s;
  s.ego_motion = Motion{{0, 0}, 1.0, 10.0, 0.1};
  Rng rng(4);
  const double sigma = deg_to_rad(0.5);
  const CompassNoise compass(0.0, sigma, rng);
  double sq = 0.0;
  const int runs = 200;
  for (int i = 0; i < runs; ++i) {
    const LocalTrajectory tr(s.beacons(s.ego_motion, &compass, &rng), s.t_ref);
    sq += std::pow(angle_diff(s.ego_motion.at(s.t_ref).yaw, tr.smoothed_yaw(s.t_ref)), 2);
  }
  // A quadratic fit over 21 readings leaves ~sqrt(9/21) of the white noise at the window's end
  // (its end-point variance factor); well below a single reading's sigma.
  EXPECT_LT(std::sqrt(sq / runs), 0.8 * sigma);
}

// Shifting every compass reading by delta (t - t_ref)^j moves the fitted c_j by exactly delta
// (the fit is linear and t^j is in its basis): the change of the relative poses over delta is
// the Jacobian, up to the curvature of the map (second order: delta = 1e-6 rad leaves ~1e-6
// relative).
void expect_jacobian_matches_a_shift_of_the_headings(const Scene& s, const std::vector<BeaconSample>& beacons) {
  const LocalTrajectory tr(beacons, s.t_ref);
  ASSERT_EQ(tr.heading_terms(), 3);
  constexpr double kDelta = 1e-6;
  // Linearity error ~ delta x second derivative (metres per rad^2 ~ 10 m) plus rounding of
  // poses ~1e-15 m over delta: 1e-5 m/rad absolute is far above both and far below the ~1-10 m/rad
  // Jacobian entries.
  constexpr double kJacobianTol = 1e-5;
  // Between beacons the Jacobian is interpolated linearly while the arc bends with the heading
  // change of its segment: off by ~ segment length x its heading change (0.7 m x 0.0125 rad) per rad.
  constexpr double kBetweenBeaconsTol = 0.02;
  for (int j = 1; j < tr.heading_terms(); ++j) {
    auto shifted = beacons;
    for (auto& b : shifted) b.yaw += kDelta * std::pow(b.time_s - s.t_ref, j);
    const LocalTrajectory moved(shifted, s.t_ref);
    for (double t = s.t_ref - s.window_s; t <= s.t_ref + 1e-9; t += 0.025) {
      const Pose2 a = tr.relative_pose(t), b = moved.relative_pose(t);
      const Eigen::Vector3d numeric((b.position - a.position).x() / kDelta, (b.position - a.position).y() / kDelta,
                                    angle_diff(a.yaw, b.yaw) / kDelta);
      const Eigen::Vector3d analytic = tr.relative_pose_jacobian(t).col(j - 1);
      const double phase = std::fmod((t - (s.t_ref - s.window_s)) / s.beacon_period + 1e-9, 1.0);
      const double tol = phase < 1e-6 ? kJacobianTol : kBetweenBeaconsTol;
      EXPECT_NEAR((numeric - analytic).head<2>().norm(), 0.0, tol) << "c_" << j << " at t = " << t;
      EXPECT_NEAR(numeric[2], analytic[2], 1e-6) << "c_" << j << " at t = " << t;
    }
  }
}

TEST(LocalTrajectory, PoseJacobianMatchesAShiftOfTheHeadingCoefficients) {
  Scene s;
  s.ego_motion = Motion{{3.0, -2.0}, 0.4, 14.0, 0.25};
  expect_jacobian_matches_a_shift_of_the_headings(s, s.beacons(s.ego_motion));
}

// A displacement given in the body frame of an earlier instant (a receiver's pseudo-beacon, in
// the frame of the beacon whose compass turned its odometry: BeaconSample::
// displacement_frame_time_s) traces the same path, and the smoothed heading at that instant turns
// it: so does the Jacobian, which here differs from the previous beacon's turn by ~0.1 m/rad.
TEST(LocalTrajectory, ADisplacementInAnEarlierFrameGivesTheSamePathAndItsOwnJacobian) {
  Scene s;
  s.ego_motion = Motion{{3.0, -2.0}, 0.4, 14.0, 0.25};
  const auto beacons = s.beacons(s.ego_motion);
  // Every displacement from the fourth on, in the frame of the beacon two before its segment's
  // start: turned by the heading change between them (the compass is exact here).
  auto framed = beacons;
  for (std::size_t i = 3; i < framed.size(); ++i) {
    const double turn = angle_diff(beacons[i - 3].yaw, beacons[i - 1].yaw);
    framed[i].displacement = Pose2{Eigen::Vector2d::Zero(), turn}.rotation() * beacons[i].displacement;
    framed[i].displacement_frame_time_s = beacons[i - 3].time_s;
  }
  const LocalTrajectory plain(beacons, s.t_ref), tr(framed, s.t_ref);
  double jacobians_differ = 0.0;
  for (double t = s.t_ref - s.window_s; t <= s.t_ref + 1e-9; t += 0.0037) {
    EXPECT_NEAR((tr.relative_pose(t).position - plain.relative_pose(t).position).norm(), 0.0, kTrajectoryTolM) << t;
    jacobians_differ =
        std::max(jacobians_differ, (tr.relative_pose_jacobian(t) - plain.relative_pose_jacobian(t)).norm());
  }
  EXPECT_GT(jacobians_differ, 0.05);
  expect_jacobian_matches_a_shift_of_the_headings(s, framed);
}

// The fit's coefficient covariance is the spread of the coefficients over compass noise draws.
TEST(LocalTrajectory, CoefficientCovarianceMatchesTheSpreadOverCompassNoise) {
  Scene s;
  s.ego_motion = Motion{{0, 0}, 1.0, 10.0, 0.2};
  const auto exact = s.beacons(s.ego_motion);
  const LocalTrajectory truth(exact, s.t_ref);
  const double sigma = deg_to_rad(0.5);
  const Eigen::MatrixXd model = truth.coefficient_covariance(sigma);
  Rng rng(8);
  const CompassNoise compass(0.0, sigma, rng);
  constexpr int kDraws = 4000;
  // Finite differences of the fitted polynomial recover the coefficients: value, slope and
  // curvature at t_ref from three evaluations spaced h apart (exact for a quadratic).
  const double h = 0.1;
  auto coefficients = [&](const LocalTrajectory& tr) {
    const double y0 = tr.smoothed_yaw(s.t_ref), ym = angle_diff(y0, tr.smoothed_yaw(s.t_ref - h)),
                 yp = angle_diff(y0, tr.smoothed_yaw(s.t_ref + h));
    return Eigen::Vector3d(y0, (yp - ym) / (2 * h), (yp + ym) / (2 * h * h));
  };
  const Eigen::Vector3d c_true = coefficients(truth);
  Eigen::Matrix3d emp = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const LocalTrajectory tr(s.beacons(s.ego_motion, &compass, &rng), s.t_ref);
    Eigen::Vector3d e = coefficients(tr) - c_true;
    e[0] = wrap_pi(e[0]);
    emp += e * e.transpose();
  }
  emp /= kDraws;
  // A variance from 4000 draws has a relative spread of sqrt(2/4000) = 2.2 %: 10 % is > 4 of those.
  constexpr double kVarianceRelTol = 0.10;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(emp(j, j) / model(j, j), 1.0, kVarianceRelTol) << "c_" << j;
}

TEST(LocalTrajectory, RejectsUnsortedOrEmptyBeacons) {
  EXPECT_THROW(LocalTrajectory({}, 0.0), std::invalid_argument);
  std::vector<BeaconSample> b(2);
  b[0].time_s = 1.0;
  b[1].time_s = 1.0;
  EXPECT_THROW(LocalTrajectory(b, 1.0), std::invalid_argument);
  b[1].time_s = 2.0;
  b[1].yaw = std::nan("");
  EXPECT_THROW(LocalTrajectory(b, 1.0), std::invalid_argument);
}

// ---- Windowed estimator ----

struct Fit {
  LocalTrajectory ego, nb;
  WindowProblem problem;
  Fit(const Scene& s, std::vector<RssObservation> obs, double prior_mean, double prior_sigma)
      : Fit(s, s.beacons(s.ego_motion), s.beacons(s.neighbour_motion), std::move(obs), prior_mean, prior_sigma) {}
  Fit(const Scene& s, const std::vector<BeaconSample>& ego_beacons, const std::vector<BeaconSample>& nb_beacons,
      std::vector<RssObservation> obs, double prior_mean, double prior_sigma)
      : ego(ego_beacons, s.t_ref), nb(nb_beacons, s.t_ref) {
    problem.neighbour = &s.neighbour;
    problem.ego_motion = &ego;
    problem.neighbour_motion = &nb;
    problem.observations = std::move(obs);
    problem.reference_time_s = s.t_ref;
    problem.heading_prior_mean = prior_mean;
    problem.heading_prior_sigma = prior_sigma;
  }
};

// A neighbour ahead in traffic: gap 3-20 m nose to tail, lateral offset up to a lane, both
// moving (range change) and turning a little, as between two frames of real driving.
Scene random_following_scene(Rng& rng, bool multiface) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  s.ego = testing::car_with_front_receiver(1, multiface);
  s.neighbour = testing::car_with_tail_lights(2);
  const double yaw = (u(rng) * 2 - 1) * kPi;
  s.ego_motion = Motion{{0, 0}, yaw, 5 + 15 * u(rng), (u(rng) * 2 - 1) * 0.2};
  const Pose2 e_ref = s.ego_motion.at(s.t_ref);
  const double gap = 3 + 17 * u(rng), lateral = (u(rng) * 2 - 1) * 3.0;
  const double rel_heading = (u(rng) * 2 - 1) * deg_to_rad(10);
  // Place the neighbour at t_ref, then run its motion backwards from there.
  const Eigen::Vector2d nb_ref = e_ref.to_world(Eigen::Vector2d(4.5 + gap, lateral));
  Motion nb{{0, 0}, 0.0, s.ego_motion.speed + (u(rng) * 2 - 1) * 2.0, (u(rng) * 2 - 1) * 0.2};
  nb.yaw0 = wrap_pi(e_ref.yaw + rel_heading - nb.yaw_rate * s.t_ref);
  nb.p0 = Eigen::Vector2d::Zero();
  nb.p0 = nb_ref - nb.at(s.t_ref).position;
  s.neighbour_motion = nb;
  return s;
}

class WindowNoiseless : public ::testing::TestWithParam<bool> {};

TEST_P(WindowNoiseless, RecoversTheTruthOverRandomFollowingScenes) {
  const bool multiface = GetParam();
  Rng rng(multiface ? 21 : 20);
  int solved = 0, skipped = 0;
  double worst = 0.0;
  constexpr int kScenes = 300;
  for (int i = 0; i < kScenes; ++i) {
    const Scene s = random_following_scene(rng, multiface);
    auto obs = s.observations();
    if (obs.size() < 20) {  // the neighbour left the field of view for most of the window
      ++skipped;
      continue;
    }
    const RelativeState truth = s.truth();
    Fit fit(s, std::move(obs), truth.heading, deg_to_rad(0.5));
    const WindowEstimator est(s.ego, testing::default_noise_night());
    const auto r = est.estimate(fit.problem);
    ASSERT_TRUE(r.status == WindowEstimator::Status::ok || r.status == WindowEstimator::Status::ambiguous)
        << i << ": " << to_string(r.status) << " " << r.message;
    const double err = (r.state.position - truth.position).norm();
    worst = std::max(worst, err);
    ASSERT_LE(err, kNoiselessWindowTolM) << "scene " << i << " truth " << truth.position.transpose() << " got "
                                         << r.state.position.transpose() << " chi2 " << r.chi2;
    EXPECT_NEAR(angle_diff(truth.heading, r.state.heading), 0.0, 1e-6);
    ++solved;
  }
  std::printf("%s: %d scenes solved, %d skipped (out of view), worst error %.3g m\n", multiface ? "multiface" : "single",
              solved, skipped, worst);
  EXPECT_GT(solved, kScenes / 2) << "the generator should mostly produce visible neighbours";
}

INSTANTIATE_TEST_SUITE_P(Receivers, WindowNoiseless, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Multiface" : "SinglePhotodiode"; });

// The estimator's reported covariance, the Cramer-Rao bound and the spread of its errors over
// noise draws must agree: the estimator is efficient at night SNR.
TEST(WindowNoisy, EmpiricalCovarianceMatchesReportedCovarianceAndTheBound) {
  Rng rng(99);
  Scene s;
  s.ego = testing::car_with_front_receiver(1, false);
  s.neighbour = testing::car_with_tail_lights(2);
  s.ego_motion = Motion{{0, 0}, 0.3, 12.0, 0.05};
  const Pose2 e_ref = s.ego_motion.at(s.t_ref);
  Motion nb{{0, 0}, 0.0, 11.0, -0.02};
  nb.yaw0 = e_ref.yaw + deg_to_rad(3) + 0.02 * s.t_ref;
  nb.p0 = e_ref.to_world(Eigen::Vector2d(4.5 + 8.0, 0.8)) - nb.at(s.t_ref).position;
  s.neighbour_motion = nb;
  const RelativeState truth = s.truth();
  const auto noise = testing::default_noise_night();
  const WindowEstimator est(s.ego, noise);
  const double prior_sigma = deg_to_rad(0.3);

  Fit truth_fit(s, s.observations(), truth.heading, prior_sigma);
  const Eigen::Matrix2d bound = est.crlb(truth_fit.problem, truth).topLeftCorner<2, 2>();

  constexpr int kDraws = 400;
  std::vector<Eigen::Vector2d> errors;
  Eigen::Matrix2d reported_sum = Eigen::Matrix2d::Zero();
  std::normal_distribution<double> prior_noise(0.0, prior_sigma);
  for (int i = 0; i < kDraws; ++i) {
    Fit fit(s, s.observations(&noise, &rng), truth.heading + prior_noise(rng), prior_sigma);
    const auto r = est.estimate(fit.problem);
    ASSERT_EQ(r.status, WindowEstimator::Status::ok) << r.message;
    errors.push_back(r.state.position - truth.position);
    reported_sum += r.covariance.topLeftCorner<2, 2>();
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& e : errors) mean += e;
  mean /= kDraws;
  Eigen::Matrix2d emp = Eigen::Matrix2d::Zero();
  for (const auto& e : errors) emp += (e - mean) * (e - mean).transpose();
  emp /= (kDraws - 1);
  const Eigen::Matrix2d reported = reported_sum / kDraws;
  std::printf("bound trace %.4g m^2, reported %.4g, empirical %.4g, bias %.3g m\n", bound.trace(), reported.trace(),
              emp.trace(), mean.norm());
  // A variance estimated from 400 draws has a relative spread of sqrt(2/400) = 7 %; 25 % is
  // beyond 3.5 of those. The reported covariance is the same formula at the estimate instead of
  // the truth: at this SNR the two differ by well under 10 %.
  EXPECT_NEAR(emp.trace() / bound.trace(), 1.0, 0.25);
  EXPECT_NEAR(reported.trace() / bound.trace(), 1.0, 0.10);
  // No bias beyond 4 standard errors of the mean.
  EXPECT_LT(mean.norm(), 4.0 * std::sqrt(bound.trace() / kDraws));
}

// ---- Snapshot modes ----

// A leader ahead of a follower with a front receiver: gap_m nose to tail and 0.8 m to the left at
// t_ref, 3 deg of relative heading, each on its own constant speed and yaw rate.
Scene leader_ahead(bool multiface, double ego_speed, double ego_yaw_rate, double nb_speed, double nb_yaw_rate, double gap_m) {
  Scene s;
  s.ego = testing::car_with_front_receiver(1, multiface);
  s.neighbour = testing::car_with_tail_lights(2);
  s.ego_motion = Motion{{0, 0}, 0.3, ego_speed, ego_yaw_rate};
  const Pose2 e_ref = s.ego_motion.at(s.t_ref);
  Motion nb{{0, 0}, 0.0, nb_speed, nb_yaw_rate};
  nb.yaw0 = e_ref.yaw + deg_to_rad(3) - nb_yaw_rate * s.t_ref;
  nb.p0 = e_ref.to_world(Eigen::Vector2d(4.5 + gap_m, 0.8)) - nb.at(s.t_ref).position;
  s.neighbour_motion = nb;
  return s;
}

// Compass white noise: both vehicles' headings inside the window come from noisy compasses
// (0.5 deg per beacon, issue 6's default). With the noise modelled (the heading coefficients as
// nuisance states) the reported covariance, the bound and the spread of the errors agree; taken
// as exact, the reported covariance is several times too small (the defect this model fixes).
struct CompassCase {
  const char* name;
  bool multiface;
  double ego_yaw_rate, nb_yaw_rate;  // [rad/s]
  double gap_m = 8.0;                // nose to tail
  double ego_speed_mps = 12.0, nb_speed_mps = 11.0;
  // Moving, the headings taken as exact understate the spread (the defect the model fixes); in a
  // standing queue the heading changes are small and that fit is not optimistic, only poorer.
  bool exact_understates = true;
};

class WindowCompassNoise : public ::testing::TestWithParam<CompassCase> {};

TEST_P(WindowCompassNoise, ReportedCovarianceIncludesTheCompassWhiteNoise) {
  const CompassCase c = GetParam();
  Rng rng(123);
  const Scene s = leader_ahead(c.multiface, c.ego_speed_mps, c.ego_yaw_rate, c.nb_speed_mps, c.nb_yaw_rate, c.gap_m);
  const RelativeState truth = s.truth();
  const auto noise = testing::default_noise_night();
  const WindowEstimator est(s.ego, noise);
  const double white = deg_to_rad(0.5), bias_sigma = deg_to_rad(0.3);
  const CompassNoise compass(0.0, white, rng);
  std::normal_distribution<double> bias_noise(0.0, bias_sigma);

  Fit truth_fit(s, s.observations(), truth.heading, bias_sigma);
  truth_fit.problem.compass_white_sigma = white;
  const Eigen::Matrix2d bound = est.crlb(truth_fit.problem, truth).topLeftCorner<2, 2>();

  constexpr int kDraws = 400;
  std::vector<Eigen::Vector2d> errors;
  Eigen::Matrix2d reported = Eigen::Matrix2d::Zero(), reported_exact = Eigen::Matrix2d::Zero();
  double chi2_per_dof = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    Fit fit(s, s.beacons(s.ego_motion, &compass, &rng), s.beacons(s.neighbour_motion, &compass, &rng),
            s.observations(&noise, &rng), 0.0, bias_sigma);
    // The prior as a localizer forms it: the smoothed compasses at t_ref, minus a bias estimate
    // that is itself off by bias_sigma.
    fit.problem.heading_prior_mean =
        wrap_pi(angle_diff(fit.ego.smoothed_yaw(s.t_ref), fit.nb.smoothed_yaw(s.t_ref)) + bias_noise(rng));
    fit.problem.compass_white_sigma = white;
    // Started at the truth: this test is about the covariance; finding the basin from the default
    // fan is WindowNoiseless's (and it would make the 1600 fits here 8x slower).
    const auto r = est.estimate(fit.problem, {truth});
    ASSERT_EQ(r.status, WindowEstimator::Status::ok) << r.message;
    EXPECT_EQ(r.nuisance_states, 4);
    chi2_per_dof += r.chi2 / r.degrees_of_freedom / kDraws;
    errors.push_back(r.state.position - truth.position);
    reported += r.covariance.topLeftCorner<2, 2>() / kDraws;
    if (i < 50) {  // the same window with the headings taken as exact
      WindowProblem exact = fit.problem;
      exact.compass_white_sigma = 0.0;
      exact.heading_prior_sigma = r.heading_prior_sigma;
      const auto re = est.estimate(exact, {r.state});
      reported_exact += re.covariance.topLeftCorner<2, 2>() / 50;
    }
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& e : errors) mean += e / kDraws;
  Eigen::Matrix2d emp = Eigen::Matrix2d::Zero();
  for (const auto& e : errors) emp += (e - mean) * (e - mean).transpose() / (kDraws - 1);
  std::printf("%s: bound trace %.4g m^2, reported %.4g, headings-exact %.4g, empirical %.4g, bias %.3g m, chi2/dof %.3f\n",
              c.name, bound.trace(), reported.trace(), reported_exact.trace(), emp.trace(), mean.norm(), chi2_per_dof);
  // As in WindowNoisy: 400 draws estimate a variance to 7 % (1 sigma); 25 % is 3.5 of those. The
  // linearised nuisance model is exact for the polynomial (it is linear in the coefficients) up to
  // the second-order terms of the integrated positions, far below that.
  EXPECT_NEAR(emp.trace() / bound.trace(), 1.0, 0.25);
  EXPECT_NEAR(reported.trace() / bound.trace(), 1.0, 0.10);
  EXPECT_LT(mean.norm(), 4.0 * std::sqrt(bound.trace() / kDraws));
  // With correct weights chi-square / dof is 1 +- sqrt(2 / dof) per window (dof ~ 100-600) and
  // its mean over 400 windows far closer: 0.05 is a model that does not explain the readings.
  EXPECT_NEAR(chi2_per_dof, 1.0, 0.05);
  // The defect this guards against: ignoring the white noise understates the spread by >= 1.5x.
  if (c.exact_understates) {
    EXPECT_GT(emp.trace() / reported_exact.trace(), 1.5);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, WindowCompassNoise,
    ::testing::Values(CompassCase{"SinglePhotodiodeStraight", false, 0.0, 0.0},
                      CompassCase{"SinglePhotodiodeBothTurning", false, 0.15, -0.1},
                      CompassCase{"MultifaceStraight", true, 0.0, 0.0},
                      CompassCase{"MultifaceBothTurning", true, 0.3, 0.25},
                      // Behind a standing car at 2.5 m: the pose-only fit's valley (test of the
                      // refinement from a given start).
                      CompassCase{"SinglePhotodiodeQueue", false, 0.0, 0.0, 2.5, 0.0, 0.0, false}),
    [](const auto& info) { return std::string(info.param.name); });

// Odometry noise: each vehicle's displacement per beacon carries white noise (issue 6's
// default: speed sigma 0.02 m/s, 1 mm per axis per 50 ms beacon), so the odometry's relative
// position at an earlier instant is off by a random walk, 6 mm rms after 1 s for the pair. A
// receiver precise to a millimetre sees that walk: a multi-face receiver 3 m behind a car in a
// queue. With the walk's modes as nuisance states the fit explains the readings (chi-square per
// degree of freedom ~1); with the displacements taken as exact its chi-square is several times
// its degrees of freedom (the demo's poor_fit rejections in queues). At 8 m the walk is below
// the light's precision and the reported covariance, the bound and the spread agree as in
// WindowCompassNoise.
struct OdometryCase {
  const char* name;
  bool multiface;
  double ego_yaw_rate, nb_yaw_rate;  // [rad/s]
  double gap_m;                      // nose to tail
  double ego_speed_mps;              // the neighbour drives 1 m/s slower
  // Empirical over reported position variance allowed. 1.25: as WindowCompassNoise (400 draws
  // estimate a variance to 7 %). In the queue the light resolves the walk at every instant, and
  // what the four modes leave of it (5 % of its variance, correlated over ~10 instants, added to
  // the readings as if independent) is worth more than its share: the spread is 2.7x the report
  // there. A known limit of the modal model (exact would be one state pair per beacon); 4 keeps
  // it from growing unnoticed.
  double max_spread_over_reported;
  bool walk_visible;  // the exact-odometry fit must then fail the chi-square
  // Options::merge_readings_s (0: every reading a row; 0.05: as the service fits them) and the
  // allowed distance of the mean chi-square per dof from 1. 0.15 allows the remainder's
  // approximation (0.92 in the queue). Merged, the remainder is a five times larger share of each
  // row's noise (the readings' own noise falls by sqrt(5), the remainder, common to them, does
  // not), and its treatment as independent between rows shows more: 0.77 in the queue over the
  // rows alone, where the fit absorbs part of the correlated walk (0.95 with the readings' own
  // statistic added, most of whose degrees of freedom lie inside the buckets, which the walk does
  // not reach); the spread is then 1.65x the report (2.7x without merging: the remainder counted
  // once per 50 ms instead of once per reading).
  double merge_s = 0.0;
  double chi2_tol = 0.15;
  // Merged, the reported variance over the readings' bound (crlb: every reading a row) may reach
  // this. 1.1 as unmerged, except in the queue: there the bound counts the remainder once per
  // reading as if independent, the merged fit once per bucket, and reports 2.3x the bound (its
  // spread is 1.37x the unmerged fit's, which reports 2.7x too little).
  double merged_report_over_bound_max = 1.10;
};

class WindowOdometryNoise : public ::testing::TestWithParam<OdometryCase> {};

TEST_P(WindowOdometryNoise, FitExplainsTheReadingsAndReportsItsSpread) {
  const OdometryCase c = GetParam();
  Rng rng(321);
  const Scene s = leader_ahead(c.multiface, c.ego_speed_mps, c.ego_yaw_rate, std::max(0.0, c.ego_speed_mps - 1.0),
                               c.nb_yaw_rate, c.gap_m);
  const RelativeState truth = s.truth();
  const auto noise = testing::default_noise_night();
  WindowEstimator::Options options;
  options.merge_readings_s = c.merge_s;
  const WindowEstimator est(s.ego, noise, options);
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  const double per_beacon = odometry.odometry_sigma_m(s.beacon_period);
  const double rate = 2.0 * per_beacon * per_beacon / s.beacon_period;  // both vehicles' walks add
  const double prior_sigma = deg_to_rad(0.3);
  std::normal_distribution<double> prior_noise(0.0, prior_sigma);

  Fit truth_fit(s, s.observations(), truth.heading, prior_sigma);
  truth_fit.problem.odometry_variance_rate = rate;
  const Eigen::Matrix2d bound = est.crlb(truth_fit.problem, truth).topLeftCorner<2, 2>();

  constexpr int kDraws = 400, kExactDraws = 50;
  std::vector<Eigen::Vector2d> errors;
  Eigen::Matrix2d reported = Eigen::Matrix2d::Zero();
  double chi2_per_dof = 0.0, exact_chi2_per_dof = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    Fit fit(s, s.beacons(s.ego_motion, nullptr, &rng, &odometry), s.beacons(s.neighbour_motion, nullptr, &rng, &odometry),
            s.observations(&noise, &rng), truth.heading + prior_noise(rng), prior_sigma);
    fit.problem.odometry_variance_rate = rate;
    // Started at the truth: this test is about the model of the noise (WindowNoiseless finds
    // the basin from the default fan).
    const auto r = est.estimate(fit.problem, {truth});
    ASSERT_EQ(r.status, WindowEstimator::Status::ok) << r.message;
    EXPECT_EQ(r.nuisance_states, 2 * est.options().odometry_modes);
    errors.push_back(r.state.position - truth.position);
    reported += r.covariance.topLeftCorner<2, 2>() / kDraws;
    chi2_per_dof += r.chi2 / r.degrees_of_freedom / kDraws;
    if (i < kExactDraws) {
      WindowProblem exact = fit.problem;
      exact.odometry_variance_rate = 0.0;
      const auto re = est.estimate(exact, {truth});
      exact_chi2_per_dof += re.chi2 / re.degrees_of_freedom / kExactDraws;
    }
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& e : errors) mean += e / kDraws;
  Eigen::Matrix2d emp = Eigen::Matrix2d::Zero();
  for (const auto& e : errors) emp += (e - mean) * (e - mean).transpose() / (kDraws - 1);
  std::printf("%s: bound trace %.4g m^2, reported %.4g, empirical %.4g, bias %.3g m, chi2/dof %.3f (exact odometry %.3f)\n",
              c.name, bound.trace(), reported.trace(), emp.trace(), mean.norm(), chi2_per_dof, exact_chi2_per_dof);
  // The report is the bound's formula at the estimate (WindowNoisy's 10 %); merged, of the means.
  if (c.merge_s == 0.0) {
    EXPECT_NEAR(reported.trace() / bound.trace(), 1.0, 0.10);
  } else {
    EXPECT_GT(reported.trace() / bound.trace(), 0.9);
    EXPECT_LT(reported.trace() / bound.trace(), c.merged_report_over_bound_max);
  }
  EXPECT_LT(emp.trace() / reported.trace(), c.max_spread_over_reported);
  EXPECT_GT(emp.trace() / reported.trace(), 0.75);  // and not pessimistic beyond the 400 draws' spread
  EXPECT_LT(mean.norm(), 4.0 * std::sqrt(emp.trace() / kDraws));  // no bias beyond 4 standard errors
  // With correct weights chi-square / dof is 1 +- sqrt(2 / dof) per window (dof ~ 20-600) and its
  // mean over 400 windows far closer; c.chi2_tol allows the remainder's approximation.
  EXPECT_NEAR(chi2_per_dof, 1.0, c.chi2_tol);
  // The defect: taken as exact, the walk makes the fit fail max_chi2_per_dof-like tests in the queue.
  if (c.walk_visible) {
    EXPECT_GT(exact_chi2_per_dof, 2.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, WindowOdometryNoise,
    ::testing::Values(OdometryCase{"SinglePhotodiodeFollowing", false, 0.0, 0.0, 8.0, 12.0, 1.25, false},
                      OdometryCase{"MultifaceFollowing", true, 0.0, 0.0, 8.0, 12.0, 1.25, false},
                      OdometryCase{"MultifaceBothTurning", true, 0.3, 0.25, 8.0, 12.0, 1.25, false},
                      OdometryCase{"MultifaceQueueCreeping", true, 0.0, 0.0, 3.0, 1.0, 4.0, true},
                      OdometryCase{"SinglePhotodiodeFollowingMerged", false, 0.0, 0.0, 8.0, 12.0, 1.25, false, 0.05},
                      OdometryCase{"MultifaceBothTurningMerged", true, 0.3, 0.25, 8.0, 12.0, 1.25, false, 0.05},
                      OdometryCase{"MultifaceQueueCreepingMerged", true, 0.0, 0.0, 3.0, 1.0, 2.2, true, 0.05, 0.3, 2.5}),
    [](const auto& info) { return std::string(info.param.name); });

// ---- Merged readings (Options::merge_readings_s) ----

// The service's bucket: 50 ms, five readings at 100 Hz.
constexpr double kMergeBucketS = 0.05;
// Noiseless, the merged model errs by the light's curvature in time inside a bucket: relative
// (relative speed x bucket / range)^2 / 8, ~1e-5 at most for these scenes (3-20 m, relative
// speed up to 2 m/s and yaw rates up to 0.2 rad/s). That is far below the noise: the position
// must stay within 5 % of the bound's standard deviation at the truth.
constexpr double kMergeNoiselessTolSd = 0.05;
// With noise the two fits see different statistics of the same readings (the means drop the
// slope inside each bucket, ~(bucket / window)^2 = 0.25 % of the information): their estimates
// differ by ~0.05 sd. 0.2 sd (RMS over the draws) is four times that.
constexpr double kMergeNoisyRmsTolSd = 0.2;
// The merged fit loses that share of information: its reported variance grows by ~0.25 %; 2 %
// allowed.
constexpr double kMergeBoundTolRel = 0.02;

TEST(WindowMergedReadings, NoiselessFitsStayFarInsideTheNoise) {
  Rng rng(31);
  WindowEstimator::Options merged;
  merged.merge_readings_s = kMergeBucketS;
  int solved = 0;
  double worst_sd = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Scene s = random_following_scene(rng, i % 2 == 1);
    auto obs = s.observations();
    if (obs.size() < 20) continue;
    const RelativeState truth = s.truth();
    Fit fit(s, std::move(obs), truth.heading, deg_to_rad(0.5));
    const WindowEstimator est(s.ego, testing::default_noise_night(), merged);
    const auto r = est.estimate(fit.problem, {truth});
    ASSERT_TRUE(r.status == WindowEstimator::Status::ok || r.status == WindowEstimator::Status::ambiguous)
        << i << ": " << to_string(r.status) << " " << r.message;
    EXPECT_EQ(r.observations_used, static_cast<int>(fit.problem.observations.size())) << "every reading counted once";
    const WindowEstimator exact(s.ego, testing::default_noise_night());
    const double sd = std::sqrt(exact.crlb(fit.problem, truth).topLeftCorner<2, 2>().trace());
    const double err_sd = (r.state.position - truth.position).norm() / sd;
    worst_sd = std::max(worst_sd, err_sd);
    ASSERT_LE(err_sd, kMergeNoiselessTolSd) << "scene " << i << ": error " << (r.state.position - truth.position).norm()
                                            << " m, bound sd " << sd << " m";
    ++solved;
  }
  std::printf("merged readings, noiseless: %d scenes, worst error %.3g of the bound's sd\n", solved, worst_sd);
  EXPECT_GT(solved, 100);
}

TEST(WindowMergedReadings, NoisyFitsAndTheBoundAgreeWithEveryReadingAsARow) {
  Rng rng(32);
  const Scene s = leader_ahead(false, 12.0, 0.05, 11.0, -0.02, 8.0);  // WindowNoisy's scene
  const RelativeState truth = s.truth();
  const auto noise = testing::default_noise_night();
  WindowEstimator::Options merged_options;
  merged_options.merge_readings_s = kMergeBucketS;
  const WindowEstimator exact(s.ego, noise), merged(s.ego, noise, merged_options);
  const double prior_sigma = deg_to_rad(0.3);
  Fit truth_fit(s, s.observations(), truth.heading, prior_sigma);
  const double bound = exact.crlb(truth_fit.problem, truth).topLeftCorner<2, 2>().trace();
  const double merged_bound = merged.crlb(truth_fit.problem, truth).topLeftCorner<2, 2>().trace();
  EXPECT_EQ(merged_bound, bound)
      << "the bound is the readings', whatever the fit merges";
  constexpr int kDraws = 200;
  double sum_sq = 0.0, reported_exact = 0.0, reported_merged = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    Fit fit(s, s.observations(&noise, &rng), truth.heading, prior_sigma);
    const auto a = exact.estimate(fit.problem, {truth});
    const auto b = merged.estimate(fit.problem, {truth});
    ASSERT_EQ(a.status, WindowEstimator::Status::ok) << a.message;
    ASSERT_EQ(b.status, WindowEstimator::Status::ok) << b.message;
    sum_sq += (a.state.position - b.state.position).squaredNorm();
    reported_exact += a.covariance.topLeftCorner<2, 2>().trace() / kDraws;
    reported_merged += b.covariance.topLeftCorner<2, 2>().trace() / kDraws;
  }
  const double rms_sd = std::sqrt(sum_sq / kDraws / bound);
  std::printf("merged readings, noisy: estimates differ by %.3g sd (RMS), reported variance ratio %.4f\n", rms_sd,
              reported_merged / reported_exact);
  EXPECT_LE(rms_sd, kMergeNoisyRmsTolSd);
  EXPECT_NEAR(reported_merged / reported_exact, 1.0, kMergeBoundTolRel);
  EXPECT_GE(reported_merged, reported_exact * (1.0 - 1e-4)) << "merging cannot add information";
}

// The chi-square of merged rows is a statistic of the readings (Prepared::within_*): what
// fit-quality tests (chi2 / dof against a threshold) conclude must not depend on merging. Three
// kinds of window, each fitted both ways from the truth over kChi2Draws noisy draws:
// - right weights and claims: chi2 / dof near 1 both ways (its mean over the draws is within
//   ~0.02 of 1 for ~200 degrees of freedom per window, plus the model's remainder);
// - the day's receiver noise weighted as the night's: a misweight, which must raise the
//   statistic by the same factor both ways;
// - one LED's power claimed too high: a model error the fit cannot absorb, which raises each
//   reading's residual by delta sigmas, hence chi2 / dof by ~delta^2 both ways (a bucket keeps its
//   five degrees of freedom). Merged rows alone would raise it by 5 delta^2 per row of five.
struct MergedChi2Case {
  const char* name;
  bool multiface;
};
class WindowMergedChi2 : public ::testing::TestWithParam<MergedChi2Case> {};

constexpr int kChi2Draws = 60;
// Right weights: the mean chi2 / dof of either fit within this of 1.
constexpr double kChi2RightTol = 0.08;
// A misweight: the merged statistic within this factor of the unmerged one.
constexpr double kChi2MisweightTolRel = 0.10;
// A model error: its excess over 1, merged over unmerged, in this range: 1 for an error constant
// inside each bucket; 1.14-1.16 measured (what the error changes inside a bucket is not seen
// merged, and that share of the degrees of freedom is imputed); 5 without the readings' own
// statistic.
constexpr double kChi2ModelExcessMin = 0.9, kChi2ModelExcessMax = 1.25;

TEST_P(WindowMergedChi2, FitQualityMeansTheSameWithAndWithoutMerging) {
  const MergedChi2Case c = GetParam();
  const Scene s = leader_ahead(c.multiface, 12.0, 0.05, 11.0, -0.02, 8.0);
  const RelativeState truth = s.truth();
  const auto night = testing::default_noise_night();
  ShotThermalParams day = night;
  day.background_current_a = ShotThermalParams::day().background_current_a;
  WindowEstimator::Options merged_options;
  merged_options.merge_readings_s = kMergeBucketS;
  const WindowEstimator exact(s.ego, night), merged(s.ego, night, merged_options);
  VehicleConfig overclaimed = s.neighbour;
  // One light's power only: both claimed high would be taken for a nearer neighbour.
  overclaimed.emitters.front().emitter.power_w *= 1.05;
  struct Kind {
    const char* name;
    const ShotThermalParams* data_noise;
    const VehicleConfig* claimed;
    double exact = 0.0, merged = 0.0;  // mean chi2 / dof
  };
  std::vector<Kind> kinds{{"right", &night, &s.neighbour}, {"day weighted as night", &day, &s.neighbour},
                          {"one light's power claimed high", &night, &overclaimed}};
  Rng rng(33);
  for (auto& k : kinds) {
    for (int i = 0; i < kChi2Draws; ++i) {
      Fit fit(s, s.observations(k.data_noise, &rng), truth.heading, deg_to_rad(0.3));
      fit.problem.neighbour = k.claimed;
      const auto a = exact.estimate(fit.problem, {truth});
      const auto b = merged.estimate(fit.problem, {truth});
      ASSERT_EQ(a.status, WindowEstimator::Status::ok) << k.name << ": " << a.message;
      ASSERT_EQ(b.status, WindowEstimator::Status::ok) << k.name << ": " << b.message;
      ASSERT_GT(b.degrees_of_freedom, b.rows) << "the readings' own degrees of freedom are counted";
      k.exact += a.chi2 / a.degrees_of_freedom / kChi2Draws;
      k.merged += b.chi2 / b.degrees_of_freedom / kChi2Draws;
    }
    std::printf("%s, %s: chi2/dof every reading a row %.3f, merged %.3f\n", c.name, k.name, k.exact, k.merged);
  }
  EXPECT_NEAR(kinds[0].exact, 1.0, kChi2RightTol);
  EXPECT_NEAR(kinds[0].merged, 1.0, kChi2RightTol);
  EXPECT_GT(kinds[1].exact, 2.0) << "the misweight must be visible to be compared";
  EXPECT_NEAR(kinds[1].merged / kinds[1].exact, 1.0, kChi2MisweightTolRel);
  EXPECT_GT(kinds[2].exact, 2.0) << "the model error must be visible to be compared";
  const double excess = (kinds[2].merged - 1.0) / (kinds[2].exact - 1.0);
  EXPECT_GE(excess, kChi2ModelExcessMin);
  EXPECT_LE(excess, kChi2ModelExcessMax);
}

INSTANTIATE_TEST_SUITE_P(Receivers, WindowMergedChi2,
                         ::testing::Values(MergedChi2Case{"SinglePhotodiode", false}, MergedChi2Case{"Multiface", true}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(WindowSnapshot, LightClusterLocalizesFromOneInstantAndItsCovarianceIsSeed002sJacobianCovariance) {
  Scene s;
  s.ego = testing::car_with_front_receiver(1, false);
  s.neighbour = testing::car_with_tail_lights(2, /*brake_light=*/true);
  s.ego_motion = Motion{{0, 0}, 0.0, 0.0, 0.0};
  s.neighbour_motion = Motion{{2.25 + 2.25 + 6.0, 1.2}, deg_to_rad(4.0), 0.0, 0.0};
  const RelativeState truth = s.truth();
  const auto obs = s.observations(nullptr, nullptr, /*single_instant=*/true);
  ASSERT_EQ(obs.size(), 3u);
  const WindowEstimator est(s.ego, testing::default_noise_night());
  // With a compass prior (1 deg: bias and white noise of two compasses) the fix is unique.
  Fit with_compass(s, obs, truth.heading, deg_to_rad(1.0));
  const auto rc = est.estimate(with_compass.problem);
  ASSERT_EQ(rc.status, WindowEstimator::Status::ok) << rc.message;
  EXPECT_LE((rc.state.position - truth.position).norm(), kNoiselessWindowTolM);

  // Without it, three readings of three unknowns have a second exact solution here (the
  // cluster seen from one side, turned the other way): reported, not guessed.
  Fit fit(s, obs, 0.0, 0.0);
  const auto amb = est.estimate(fit.problem);
  ASSERT_EQ(amb.status, WindowEstimator::Status::ambiguous) << amb.message;
  double best = (amb.state.position - truth.position).norm();
  for (const auto& a : amb.alternatives) best = std::min(best, (a.position - truth.position).norm());
  EXPECT_LE(best, kNoiselessWindowTolM) << "the truth is one of the reported minima";

  // Started at the truth, the square system's covariance can be compared with seed 002's.
  const auto r = est.estimate(fit.problem, {truth});
  ASSERT_EQ(r.status, WindowEstimator::Status::ok) << r.message;
  EXPECT_LE((r.state.position - truth.position).norm(), kNoiselessWindowTolM);

  // Seed 002 Sec. III: P = J^-1 R J^-T with J the Jacobian of the readings with respect to the
  // unknowns and R the noise covariance. Here J by central differences of predict().
  Eigen::Matrix3d j;
  const double h[3] = {1e-5, 1e-5, 1e-7};
  for (int c = 0; c < 3; ++c) {
    RelativeState plus = truth, minus = truth;
    if (c < 2) {
      plus.position[c] += h[c];
      minus.position[c] -= h[c];
    } else {
      plus.heading += h[c];
      minus.heading -= h[c];
    }
    for (int k = 0; k < 3; ++k)
      j(k, c) = (est.predict(fit.problem, obs[k], plus) - est.predict(fit.problem, obs[k], minus)) / (2 * h[c]);
  }
  Eigen::Matrix3d rcov = Eigen::Matrix3d::Zero();
  const ShotThermalNoise n(testing::default_noise_night(), s.ego.detectors[0].detector.area_m2);
  for (int k = 0; k < 3; ++k) rcov(k, k) = std::pow(n.sigma_w(obs[k].rss_w), 2);
  const Eigen::Matrix3d p = j.inverse() * rcov * j.inverse().transpose();
  // Central differences are accurate to ~1e-8 relative here; 1e-4 leaves room for the
  // conditioning of a 3x3 inverse.
  EXPECT_LE((p - r.covariance).norm(), 1e-4 * p.norm());
}

class MultifaceSnapshot : public ::testing::TestWithParam<int> {};

TEST_P(MultifaceSnapshot, OneLedSeenByThreeOrMoreFacesLocalizesFromOneInstant) {
  const int faces = GetParam();
  Scene s;
  s.ego.station_id = 1;
  for (int f = 0; f < faces; ++f) {
    const double bore = deg_to_rad(-35.0 + 70.0 * f / (faces - 1));
    s.ego.detectors.push_back({static_cast<std::uint32_t>(f), testing::default_photodiode(), Eigen::Vector2d(2.25, 0), bore});
  }
  s.neighbour = testing::car_with_tail_lights(2);
  s.neighbour.emitters.pop_back();  // one LED
  s.ego_motion = Motion{{0, 0}, 1.0, 0.0, 0.0};
  Rng rng(faces);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Pose2 e = s.ego_motion.at(s.t_ref);
    const double psi = deg_to_rad(8.0) * u(rng);
    s.neighbour_motion = Motion{e.to_world(Eigen::Vector2d(8.0 + 4.0 * u(rng), 1.5 * u(rng))), e.yaw + psi, 0.0, 0.0};
    const RelativeState truth = s.truth();
    const auto obs = s.observations(nullptr, nullptr, true);
    if (static_cast<int>(obs.size()) < 3) continue;
    Fit fit(s, obs, truth.heading, deg_to_rad(5.0));  // a weak compass prior only
    const WindowEstimator est(s.ego, testing::default_noise_night());
    const auto r = est.estimate(fit.problem);
    ASSERT_NE(r.status, WindowEstimator::Status::degenerate) << r.message;
    EXPECT_LE((r.state.position - truth.position).norm(), kNoiselessWindowTolM) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Faces, MultifaceSnapshot, ::testing::Values(3, 5));

// ---- Ambiguity and degenerate windows ----

// The lateral offset of the neighbour: its mirror lies twice that away. 0.3 m puts the two
// minima 0.6 m apart, just beyond ambiguity_separation_m (0.5 m), where the search's fan has
// its starts run into one basin or the other: a start stops early only inside one sigma of a
// minimum already found, so the second one must still be found.
class WindowAmbiguity : public ::testing::TestWithParam<double> {};

TEST_P(WindowAmbiguity, MirrorSymmetricTruthIsReportedAsAmbiguousWithBothMinima) {
  // One LED and one photodiode, both on the vehicles' axes, moving straight along the same
  // line: the neighbour at +y and its mirror at -y give identical readings at every sample.
  const double lateral = GetParam();
  Scene s;
  s.ego.station_id = 1;
  s.ego.detectors.push_back({0, testing::default_photodiode(), Eigen::Vector2d(2.25, 0), 0.0});
  s.neighbour.station_id = 2;
  s.neighbour.emitters.push_back({0, Emitter{1.0, Emitter::lambertian_order_from_half_angle(deg_to_rad(30))},
                                  Eigen::Vector2d(-2.25, 0), kPi});
  s.ego_motion = Motion{{0, 0}, 0.0, 12.0, 0.0};
  s.neighbour_motion = Motion{{14.0, lateral}, 0.0, 10.0, 0.0};  // closing in: the range changes
  Fit fit(s, s.observations(), 0.0, deg_to_rad(0.5));
  const WindowEstimator est(s.ego, testing::default_noise_night());
  const auto r = est.estimate(fit.problem);
  ASSERT_EQ(r.status, WindowEstimator::Status::ambiguous) << r.message;
  ASSERT_FALSE(r.alternatives.empty());
  const RelativeState truth = s.truth();
  const Eigen::Vector2d mirror(truth.position.x(), -truth.position.y());
  const double e_best = std::min((r.state.position - truth.position).norm(), (r.state.position - mirror).norm());
  const double e_alt = std::min((r.alternatives[0].position - truth.position).norm(), (r.alternatives[0].position - mirror).norm());
  EXPECT_LE(e_best, kNoiselessWindowTolM);
  EXPECT_LE(e_alt, kNoiselessWindowTolM);
  EXPECT_NEAR((r.state.position - r.alternatives[0].position).norm(), 2.0 * lateral, 2.0 * kNoiselessWindowTolM);
}

INSTANTIATE_TEST_SUITE_P(LateralOffsets, WindowAmbiguity, ::testing::Values(1.5, 0.3));

TEST(WindowDegenerate, OneReadingIsDegenerate) {
  Scene s;
  s.ego = testing::car_with_front_receiver(1, false);
  s.neighbour = testing::car_with_tail_lights(2);
  s.neighbour.emitters.pop_back();
  s.neighbour_motion = Motion{{10.0, 0.5}, 0.0, 0.0, 0.0};
  auto obs = s.observations(nullptr, nullptr, true);
  ASSERT_EQ(obs.size(), 1u);
  Fit fit(s, obs, 0.0, deg_to_rad(0.5));
  const auto r = WindowEstimator(s.ego, testing::default_noise_night()).estimate(fit.problem);
  EXPECT_EQ(r.status, WindowEstimator::Status::degenerate) << r.message;
}

// Found by fuzzing: a neighbour's beacon that describes an LED the channel model refuses (here a
// power that underflows) is bad data, not configuration: its readings are left out, no throw.
TEST(WindowDegenerate, AnEmitterThatFormsNoChannelLeavesItsReadingsOutInsteadOfThrowing) {
  Scene s;
  s.ego = testing::car_with_front_receiver(1, false);
  s.neighbour = testing::car_with_tail_lights(2);
  s.ego_motion = Motion{{0, 0}, 0.0, 10.0, 0.0};
  s.neighbour_motion = Motion{{12.0, 0.5}, 0.0, 10.0, 0.0};
  auto obs = s.observations();
  ASSERT_FALSE(obs.empty());
  for (auto& e : s.neighbour.emitters) e.emitter.power_w = 1e-320;
  Fit fit(s, std::move(obs), 0.0, deg_to_rad(0.5));
  const WindowEstimator est(s.ego, testing::default_noise_night());
  WindowEstimator::Result r;
  ASSERT_NO_THROW(r = est.estimate(fit.problem));
  EXPECT_EQ(r.status, WindowEstimator::Status::no_observations);
  EXPECT_NE(r.message.find("forms no channel"), std::string::npos) << r.message;
}

TEST(WindowDegenerate, UnknownLedsAndSaturatedReadingsLeaveNoObservations) {
  Scene s;
  s.ego = testing::car_with_front_receiver(1, false);
  s.neighbour = testing::car_with_tail_lights(2);
  s.neighbour_motion = Motion{{10.0, 0.5}, 0.0, 0.0, 0.0};
  auto obs = s.observations();
  for (auto& o : obs) o.led_id += 10;
  Fit fit(s, obs, 0.0, deg_to_rad(0.5));
  const WindowEstimator est(s.ego, testing::default_noise_night());
  EXPECT_EQ(est.estimate(fit.problem).status, WindowEstimator::Status::no_observations);

  WindowEstimator::Options o;
  o.saturation_w = 1e-12;  // everything saturates
  Fit fit2(s, s.observations(), 0.0, deg_to_rad(0.5));
  EXPECT_EQ(WindowEstimator(s.ego, testing::default_noise_night(), o).estimate(fit2.problem).status,
            WindowEstimator::Status::no_observations);
  Fit empty(s, {}, 0.0, 0.0);
  EXPECT_EQ(est.estimate(empty.problem).status, WindowEstimator::Status::no_observations);
}

TEST(WindowEstimatorConfig, InvalidOptionsAndReceiversThrowAtConstruction) {
  const VehicleConfig none;
  EXPECT_THROW(WindowEstimator(none, testing::default_noise_night()), std::invalid_argument);
  WindowEstimator::Options o;
  o.huber_threshold = 0.0;
  EXPECT_THROW(WindowEstimator(testing::car_with_front_receiver(1, false), testing::default_noise_night(), o),
               std::invalid_argument);
  VehicleConfig dup = testing::car_with_front_receiver(1, true);
  dup.detectors[1].detector_id = dup.detectors[0].detector_id;
  EXPECT_THROW(WindowEstimator(dup, testing::default_noise_night()), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp

namespace v2vlp {
namespace {

// DESIGN.md's table of the Cramer-Rao bound at the default sensors (leader with two 1 W tail
// lights at +-0.7 m, 30 deg; follower with one 39.7 mm^2 front photodiode, FoV 70 deg, n = 1.5,
// or three faces at -35/0/+35 deg; night; 100 samples over 1 s; static). The table is printed to
// 1 mm, so each entry is matched to half a millimetre plus 5 % (the table's own rounding of the
// noise parameters).
struct DesignRow {
  bool multiface;
  double gap_m, heading_sigma_deg, position_sigma_m;
};

TEST(WindowCramerRao, ReproducesTheDesignNoteTable) {
  const DesignRow rows[] = {
      {false, 5, 1e-9, 0.001}, {false, 5, 0.1, 0.012}, {false, 5, 0.3, 0.035}, {false, 5, 0.71, 0.082},
      {false, 10, 1e-9, 0.010}, {false, 10, 0.1, 0.021}, {false, 10, 0.3, 0.058}, {false, 10, 0.71, 0.136},
      {false, 20, 1e-9, 0.144}, {false, 20, 0.1, 0.148}, {false, 20, 0.3, 0.177}, {false, 20, 0.71, 0.283},
      {true, 5, 0.71, 0.001},   {true, 10, 0.71, 0.008},  {true, 20, 0.71, 0.055},
      {true, 5, 5.0, 0.001},    {true, 10, 5.0, 0.008},   {true, 20, 5.0, 0.055},  // "the same with a 5 deg prior"
  };
  for (const auto& row : rows) {
    testing::Scene s;
    s.ego = testing::car_with_front_receiver(1, row.multiface);
    s.neighbour = testing::car_with_tail_lights(2);
    s.neighbour_motion = testing::Motion{{4.5 + row.gap_m, 0.0}, 0.0, 0.0, 0.0};
    s.window_s = 0.99;  // 100 samples at 100 Hz
    const LocalTrajectory e(s.beacons(s.ego_motion), s.t_ref), n(s.beacons(s.neighbour_motion), s.t_ref);
    WindowProblem p;
    p.neighbour = &s.neighbour;
    p.ego_motion = &e;
    p.neighbour_motion = &n;
    p.observations = s.observations();
    p.heading_prior_sigma = deg_to_rad(row.heading_sigma_deg);
    const Eigen::Matrix3d c = WindowEstimator(s.ego, testing::default_noise_night()).crlb(p, s.truth());
    const double sigma = std::sqrt(c(0, 0) + c(1, 1));
    EXPECT_NEAR(sigma, row.position_sigma_m, 0.0005 + 0.05 * row.position_sigma_m)
        << (row.multiface ? "multiface" : "single") << " gap " << row.gap_m << " m, heading " << row.heading_sigma_deg << " deg";
  }
}

}  // namespace
}  // namespace v2vlp

namespace v2vlp {
namespace {

// ---- Tracking (WindowEstimator::update) ----
//
// A tracker's windows slide over one drive (readings and beacon noise drawn once), each started
// from the previous result carried by the odometry, as the localization service does. The fast
// path must give what the full procedure from the same start gives, and fall back to it when the
// carried state is not this window's minimum.

// The fast path stops once its last (applied) Gauss-Newton step is below 0.01 standard deviation
// of the fit; the steps contract by <= 0.1 each, so it is ~1e-3 sd from the exact minimum, and
// the full procedure (LM, stopped at 1 um / 1 urad) ~1e-4 sd. 1e-2 sd is what the stop criterion
// allows, with the full procedure's own error on top: a difference a hundred times below the
// estimate's own uncertainty.
constexpr double kTrackStateTolSd = 1e-2;
// The covariance is the inverse information at points ~1e-3 sd apart (and with the odometry
// remainder at each): it changes with the readings' gradients over that distance, ~1e-4
// relative in the drives here; 1e-2 (Frobenius, relative) bounds it with margin.
constexpr double kTrackCovarianceTolRel = 1e-2;
// chi-square at points ~1e-3 sd from the minimum differs from it by the step's square.
constexpr double kTrackChi2Tol = 1e-2;

struct TrackDrive {
  const char* name;
  Scene scene;
  int windows, step_samples;
};

// Drives with the service's noise: night receiver, compasses 0.5 deg white, odometry issue 6's.
// A window slid by 0.1 s, started from the previous minimum carried by the motion its nuisance
// states correct (Carried), takes two Gauss-Newton steps: the new readings' pull (a few
// sigmas) and one that shows convergence (steps contract by ~0.05). 2.06 linearisations on
// average over the random drives, 2.33 over the awkward ones (the queue's 2.91); with the pose
// carried by the trajectories as fitted, beside nuisance states that correct them, 2.31
// (multiface) and 3.05 (the field-of-view edge 4.22, two of its windows falling back).
constexpr double kSlidLinearisationsMax = 2.2;
constexpr double kAwkwardSlidLinearisationsMax = 2.6;

struct TrackCounts {
  int windows = 0, tracked = 0;
  int slid_tracked = 0, slid_linearisations = 0;  // tracked windows slid by 0.1 s, their evaluations
};

void check_drive(const TrackDrive& d, Rng& rng, TrackCounts* counts) {
  const auto noise = testing::default_noise_night();
  const double white = deg_to_rad(0.5);
  const CompassNoise compass(0.0, white, rng);
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  const double per_sample = odometry.odometry_sigma_m(d.scene.sample_period);
  const auto windows = testing::sliding_windows(d.scene, d.windows, d.step_samples, &noise, &rng, &compass, &odometry);
  const WindowEstimator est(d.scene.ego, noise);
  std::optional<WindowEstimator::Result> previous;
  double previous_t = 0.0;
  for (const auto& w : windows) {
    if (w.observations.size() < 20) {  // the neighbour left the field of view
      previous.reset();
      continue;
    }
    const LocalTrajectory ego(w.ego_beacons, w.t_ref), nb(w.nb_beacons, w.t_ref);
    WindowProblem p;
    p.neighbour = &d.scene.neighbour;
    p.ego_motion = &ego;
    p.neighbour_motion = &nb;
    p.observations = w.observations;
    p.reference_time_s = w.t_ref;
    p.heading_prior_mean = angle_diff(ego.smoothed_yaw(w.t_ref), nb.smoothed_yaw(w.t_ref));
    p.heading_prior_sigma = deg_to_rad(0.3);
    p.compass_white_sigma = white;
    p.odometry_variance_rate = 2.0 * per_sample * per_sample / d.scene.sample_period;
    if (!previous) {
      previous = est.estimate(p, {w.truth});
      previous_t = w.t_ref;
      if (previous->status != WindowEstimator::Status::ok) previous.reset();
      continue;
    }
    WindowEstimator::Carried carried;
    carried.state = carry_relative_state(previous->state, previous_t, ego, nb);
    carried.nuisance = previous->nuisance;
    const auto full = est.estimate(p, {carried.state});
    const auto fast = est.update(p, carried);
    ++counts->windows;
    const std::string where = std::string(d.name) + " t_ref " + std::to_string(w.t_ref);
    if (fast.tracked) {
      ++counts->tracked;
      if (d.step_samples == 10) {
        ++counts->slid_tracked;
        counts->slid_linearisations += fast.evaluations;
      }
      ASSERT_EQ(full.status, WindowEstimator::Status::ok) << where << ": the fast path took a window the search finds " << to_string(full.status);
      EXPECT_EQ(fast.status, WindowEstimator::Status::ok) << where;
      const Eigen::Vector3d sd = full.covariance.diagonal().cwiseSqrt();
      EXPECT_LE(std::abs(fast.state.position.x() - full.state.position.x()), kTrackStateTolSd * sd[0]) << where;
      EXPECT_LE(std::abs(fast.state.position.y() - full.state.position.y()), kTrackStateTolSd * sd[1]) << where;
      EXPECT_LE(std::abs(angle_diff(full.state.heading, fast.state.heading)), kTrackStateTolSd * sd[2]) << where;
      EXPECT_LE((fast.covariance - full.covariance).norm(), kTrackCovarianceTolRel * full.covariance.norm()) << where;
      EXPECT_NEAR(fast.chi2, full.chi2, kTrackChi2Tol) << where;
      EXPECT_NEAR(fast.cost, full.cost, kTrackChi2Tol) << where;
      EXPECT_NEAR(fast.heading_information_from_light, full.heading_information_from_light,
                  kTrackCovarianceTolRel * full.heading_information_from_light + 1e-9) << where;
      EXPECT_EQ(fast.degrees_of_freedom, full.degrees_of_freedom);
      EXPECT_TRUE(fast.alternatives.empty());
    } else {
      // The fallback is the full procedure itself.
      EXPECT_EQ(fast.status, full.status) << where;
      EXPECT_EQ(fast.state.position, full.state.position) << where;
      EXPECT_EQ(fast.state.heading, full.state.heading) << where;
      EXPECT_EQ(fast.alternatives.size(), full.alternatives.size()) << where;
    }
    previous = fast;
    previous_t = w.t_ref;
    if (fast.status != WindowEstimator::Status::ok) previous.reset();
  }
}

TEST(WindowTracking, FastPathAgreesWithTheFullProcedureOverSlidingWindows) {
  for (const bool multiface : {false, true}) {
    Rng rng(multiface ? 41 : 40);
    TrackCounts counts;
    for (int i = 0; i < 25; ++i) {
      // Slid by one sample (the benchmark's tracker) and by 0.1 s (the service's update period).
      check_drive({"random", random_following_scene(rng, multiface), 4, i % 2 == 0 ? 1 : 10}, rng, &counts);
    }
    std::printf("%s: %d of %d windows tracked; slid by 0.1 s, %.2f linearisations each\n", multiface ? "multiface" : "single",
                counts.tracked, counts.windows, static_cast<double>(counts.slid_linearisations) / std::max(1, counts.slid_tracked));
    // Most windows of a drive are the carried minimum, refined: the fast path must take them.
    EXPECT_GT(counts.tracked, counts.windows * 3 / 4);
    EXPECT_LE(counts.slid_linearisations, kSlidLinearisationsMax * counts.slid_tracked);
  }
}

TEST(WindowTracking, AgreesOnAwkwardDrives) {
  Rng rng(43);
  std::vector<TrackDrive> drives;
  {
    // Near the field of view's edge: the neighbour 40 deg off a single front photodiode's axis
    // at 5 m and pulling further aside (readings leave the window as it slides).
    Scene s = leader_ahead(false, 10.0, 0.0, 10.0, 0.0, 2.0);
    const Pose2 e = s.ego_motion.at(s.t_ref);
    Motion nb{{0, 0}, e.yaw + deg_to_rad(8), 10.5, 0.0};
    nb.p0 = e.to_world(Eigen::Vector2d(6.5, 3.5)) - nb.at(s.t_ref).position;
    s.neighbour_motion = nb;
    drives.push_back({"field-of-view edge", s, 12, 10});
  }
  // No rotation at all: the heading rests on the compass prior alone.
  drives.push_back({"straight", leader_ahead(false, 12.0, 0.0, 11.0, 0.0, 8.0), 12, 10});
  drives.push_back({"straight multiface", leader_ahead(true, 12.0, 0.0, 11.0, 0.0, 8.0), 12, 10});
  {
    // Both headings cross +-pi during the drive (the compasses and the polynomials unwrap).
    Scene s = leader_ahead(false, 12.0, 0.2, 11.0, 0.2, 8.0);
    const double turn = kPi - 0.1 - s.ego_motion.at(s.t_ref).yaw;
    s.ego_motion.yaw0 += turn;
    s.neighbour_motion.yaw0 += turn;
    const Eigen::Matrix2d r = Pose2{Eigen::Vector2d::Zero(), turn}.rotation();
    s.ego_motion.p0 = r * s.ego_motion.p0;
    s.neighbour_motion.p0 = r * s.neighbour_motion.p0;
    drives.push_back({"heading wrap", s, 12, 10});
  }
  // Behind a standing car at 2.5 m (WindowCompassNoise's valley of lateral offset against heading).
  drives.push_back({"queue", leader_ahead(false, 0.0, 0.0, 0.0, 0.0, 2.5), 12, 10});
  TrackCounts all;
  for (const auto& d : drives) {
    TrackCounts counts;
    check_drive(d, rng, &counts);
    all.slid_tracked += counts.slid_tracked;
    all.slid_linearisations += counts.slid_linearisations;
    std::printf("%s: %d of %d windows tracked; %.2f linearisations each\n", d.name, counts.tracked, counts.windows,
                static_cast<double>(counts.slid_linearisations) / std::max(1, counts.slid_tracked));
    EXPECT_GT(counts.windows, 0) << d.name;
  }
  EXPECT_LE(all.slid_linearisations, kAwkwardSlidLinearisationsMax * all.slid_tracked);
}

TEST(WindowTracking, FallsBackWhenTheCarriedStateIsNotTheWindowsMinimum) {
  const Scene s = leader_ahead(false, 12.0, 0.05, 11.0, -0.02, 8.0);
  const RelativeState truth = s.truth();
  Rng rng(44);
  const auto noise = testing::default_noise_night();
  Fit fit(s, s.observations(&noise, &rng), truth.heading, deg_to_rad(0.3));
  fit.problem.compass_white_sigma = deg_to_rad(0.5);
  fit.problem.odometry_variance_rate = 2.0 * 1e-6 / 0.05;
  const WindowEstimator est(s.ego, noise);
  const auto reference = est.estimate(fit.problem, {truth});
  ASSERT_EQ(reference.status, WindowEstimator::Status::ok);

  WindowEstimator::Carried good;
  good.state = reference.state;
  good.nuisance = reference.nuisance;
  const auto tracked = est.update(fit.problem, good);
  EXPECT_TRUE(tracked.tracked) << "a window's own minimum is converged at once";

  const auto expect_fallback = [&](const RelativeState& wrong, const char* what) {
    WindowEstimator::Carried carried = good;
    carried.state = wrong;
    const auto r = est.update(fit.problem, carried);
    const auto full = est.estimate(fit.problem, {wrong});
    EXPECT_FALSE(r.tracked) << what;
    EXPECT_EQ(r.status, full.status) << what;
    EXPECT_EQ(r.state.position, full.state.position) << what;
    EXPECT_EQ(r.state.heading, full.state.heading) << what;
  };
  // The mirror image across the photodiode's axis: with one photodiode the light alone cannot
  // tell it (the compass prior can).
  expect_fallback({{reference.state.position.x(), -reference.state.position.y()}, -reference.state.heading}, "mirror");
  // A jump: another vehicle took the identity, or the odometry broke.
  expect_fallback({reference.state.position + Eigen::Vector2d(1.0, 0.5), reference.state.heading}, "jump");
  expect_fallback({reference.state.position, reference.state.heading + deg_to_rad(20)}, "heading jump");
  // An ambiguous previous result keeps the full search.
  WindowEstimator::Carried ambiguous = good;
  ambiguous.alternatives.push_back({{reference.state.position.x(), -reference.state.position.y()}, 0.0});
  EXPECT_FALSE(est.update(fit.problem, ambiguous).tracked);
}

// One tail light 5 % brighter than its beacon says: no state explains the readings, and the fast
// path's minimum from the carried start fails the chi-square test. The search that follows keeps
// that minimum in place of refining the carried start again (the same start, the same basin): it
// must find what the full procedure from that start finds.
TEST(WindowTracking, AfterAPoorFitTheFallbackFindsWhatTheFullProcedureFinds) {
  const Scene s = leader_ahead(false, 12.0, 0.05, 11.0, -0.02, 8.0);
  const RelativeState truth = s.truth();
  Rng rng(45);
  const auto noise = testing::default_noise_night();
  auto obs = s.observations(&noise, &rng);
  for (auto& o : obs)
    if (o.led_id == s.neighbour.emitters.front().led_id) o.rss_w *= 1.05;
  Fit fit(s, std::move(obs), truth.heading, deg_to_rad(0.3));
  fit.problem.compass_white_sigma = deg_to_rad(0.5);
  fit.problem.odometry_variance_rate = 2.0 * 1e-6 / 0.05;
  const WindowEstimator est(s.ego, noise);
  const auto reference = est.estimate(fit.problem, {truth});
  ASSERT_EQ(reference.status, WindowEstimator::Status::ok);
  ASSERT_GT(reference.chi2, 2.0 * reference.degrees_of_freedom) << "the brighter light must spoil the fit";
  WindowEstimator::Carried carried;
  carried.state = reference.state;
  carried.nuisance = reference.nuisance;
  const auto r = est.update(fit.problem, carried);
  const auto full = est.estimate(fit.problem, {carried.state});
  EXPECT_FALSE(r.tracked);
  ASSERT_EQ(r.status, full.status);
  const Eigen::Vector3d sd = full.covariance.diagonal().cwiseSqrt();
  EXPECT_LE(std::abs(r.state.position.x() - full.state.position.x()), kTrackStateTolSd * sd[0]);
  EXPECT_LE(std::abs(r.state.position.y() - full.state.position.y()), kTrackStateTolSd * sd[1]);
  EXPECT_LE(std::abs(angle_diff(full.state.heading, r.state.heading)), kTrackStateTolSd * sd[2]);
  EXPECT_LE((r.covariance - full.covariance).norm(), kTrackCovarianceTolRel * full.covariance.norm());
  // A chi-square of thousands at points ~1e-3 sd apart: the same to its relative 1e-4.
  EXPECT_NEAR(r.chi2, full.chi2, 1e-4 * full.chi2);
}

TEST(WindowTracking, InvalidTrackOptionsThrow) {
  const auto rx = testing::car_with_front_receiver(1, false);
  WindowEstimator::Options o;
  o.track_max_linearisations = 0;
  EXPECT_THROW(WindowEstimator(rx, testing::default_noise_night(), o), std::invalid_argument);
  o = WindowEstimator::Options{};
  o.track_converged_sigmas = 0.0;
  EXPECT_THROW(WindowEstimator(rx, testing::default_noise_night(), o), std::invalid_argument);
  o = WindowEstimator::Options{};
  o.track_max_step_sigmas = std::nan("");
  EXPECT_THROW(WindowEstimator(rx, testing::default_noise_night(), o), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp
