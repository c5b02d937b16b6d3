// WindowPoseEstimator through the FrameMatcher, as the service sees it: beacons and photodiode
// samples generated from the forward model (localization/tests/window_sim.hpp), matched, fed in.
#include "v2vlp/participants/window_pose_estimator.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "../../localization/tests/window_sim.hpp"
#include "drive.hpp"
#include "rotation_scenario.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/frame_matcher.hpp"

namespace window_pose_estimator_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
using v2vlp::test::random_pair;
using v2vlp::test::run;
using v2vlp::test::Stream;
using v2vlp::test::truth;
using v2vlp::test::Vehicle;
using v2vlp::testing::Motion;
using v2vlp::testing::Scene;

// Snapshot poses use one instant only: both yaws come from linear interpolation between beacons,
// exact for the constant yaw rates of these scenes, and no odometry enters. What remains is the
// LM tolerance (relative step 1e-10) on metre-sized states: 1e-6 m leaves wide room.
constexpr double kSnapshotTolerance = 1e-6;

std::vector<RelativePoseEstimate> only(const std::vector<RelativePoseEstimate>& poses, const std::string& method) {
  std::vector<RelativePoseEstimate> out;
  for (const auto& p : poses)
    if (p.method == method) out.push_back(p);
  return out;
}

// Largest offset of the matcher's odometry from the true path: between beacons Delta t apart it
// interpolates the centre linearly, i.e. on the chord of an arc of radius v / omega, which lies
// v Delta t (omega Delta t) / 8 off the arc at most (the sagitta).
double sagitta(const Motion& m, double dt) { return m.speed * dt * std::abs(m.yaw_rate) * dt / 8.0; }

TEST(WindowPoseEstimator, NoiselessMovingVehiclesGiveWindowPosesAtTheTruthWithinTheOdometryInterpolationError) {
  // The pseudo-beacons between two real beacons carry the matcher's linearly interpolated
  // odometry, off the true arc by up to the sagitta (0.5 mm at 15 m/s, 0.1 rad/s, 20 Hz
  // beacons). The fit spreads that offset over the window; bound the pose error by a small
  // multiple of it plus the LM tolerance. 1e-3 m covers every scene drawn here. The multiple
  // measured: 0.74 with every reading its own row; 2.65 with the readings merged per 50 ms as the
  // service fits them, in the first windows (0.2 s: four buckets per light, the offset's
  // 50 ms period unresolved inside each), 1.3 from 0.5 s on, 1.03 once the window is full (1 s).
  constexpr double kWindowTolerance = 1e-3;
  constexpr double kSagittaFactor = 3.0;
  constexpr double kBeaconPeriod = 0.05;
  Rng rng(20240606);
  int checked = 0, ambiguous = 0, total = 0;
  double worst = 0.0;
  for (int scene = 0; scene < 40; ++scene) {
    const bool multiface = scene % 2 == 1;
    auto [ego, leader] = random_pair(rng, multiface);
    WindowPoseEstimatorOptions o;
    o.snapshot = false;
    WindowPoseEstimator est(ego.config, o);
    const Stream r = run(ego, {leader}, 2.5, est, nullptr, nullptr, 0.0, 0.0, kBeaconPeriod);
    const double bound =
        std::min(kWindowTolerance, 1e-6 + kSagittaFactor * std::max(sagitta(ego.motion, kBeaconPeriod),
                                                                     sagitta(leader.motion, kBeaconPeriod)));
    for (const auto& p : only(r.poses, "window")) {
      ++total;
      EXPECT_EQ(p.ego_station_id, 1u);
      EXPECT_EQ(p.neighbour_station_id, 2u);
      ASSERT_TRUE(p.covariance.has_value());
      if (p.status != "ok") {
        ++ambiguous;
        continue;
      }
      const RelativeState t = truth(ego, leader, p.time_s);
      const double err = (p.position_body - t.position).norm();
      worst = std::max(worst, err);
      EXPECT_LE(err, bound) << "scene " << scene << " t=" << p.time_s << (multiface ? " multiface" : " single");
      ++checked;
    }
  }
  // 2.5 s at 10 Hz, less the first windows with too few readings: ~23 per scene.
  EXPECT_GE(checked, 40 * 15) << "worst " << worst;
  // Noiseless readings with the exact compass prior leave no mirror minimum of equal fit.
  EXPECT_LE(ambiguous, total / 20);
}

// Normalised errors squared of window poses against the truth, over scenes: their mean and the
// band it must fall in (the NEES tests below; their comments give the band's reasoning).
struct Nees {
  double sum = 0.0;
  int n = 0;
  void add(const RelativePoseEstimate& p, const RelativeState& truth) {
    const Eigen::Vector2d e = p.position_body - truth.position;
    sum += e.dot(p.covariance->ldlt().solve(e));
    ++n;
  }
  // One ok window pose per non-overlapping second of a run, from 1 s on: independent samples.
  void add_one_per_second(const Stream& r, const Vehicle& ego, const Vehicle& other) {
    double next = 1.0;
    for (const auto& p : only(r.poses, "window")) {
      if (p.status != "ok" || p.time_s < next - 1e-9) continue;
      next = p.time_s + 1.0;
      add(p, truth(ego, other, p.time_s));
    }
  }
  // `what` names the case (the fleet...) in the failure and in the test's mean_nees_* property.
  void expect_mean_within(double low, double high, int min_samples, const std::string& what) const {
    ASSERT_GE(n, min_samples) << what;
    const double mean = sum / n;
    ::testing::Test::RecordProperty("mean_nees_" + what, std::to_string(mean));
    EXPECT_GE(mean, low) << n << " windows, " << what;
    EXPECT_LE(mean, high) << n << " windows, " << what;
  }
};

TEST(WindowPoseEstimator, WithNightShotNoiseTheWindowErrorIsConsistentWithItsReportedCovariance) {
  // Normalised error squared e^T C^-1 e of the 2x2 position covariance: chi-square with 2 dof,
  // mean 2, when the covariance is right. One pose per scene and per non-overlapping window keeps
  // the samples independent; over >= 100 of them the mean has a standard deviation of at most
  // 2 / sqrt(100) = 0.2. The band [1.2, 3.0] is 4 sigma around 2 (the covariance is a
  // linearisation, and the odometry interpolation adds up to ~1 mm): a covariance off by a factor
  // of 2 in either direction falls out.
  constexpr double kNeesLow = 1.2, kNeesHigh = 3.0;
  // Each vehicle's compass carries a constant bias of 0.5 deg (the options' default, inside the
  // heading prior) but no white noise: the receiver noise alone against the covariance. The next
  // test adds the white noise, at highway speed, where it also enters the odometry.
  constexpr double kCompassWhite = 0.0, kCompassBias = 0.008726646259971648;  // 0.5 deg
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  for (const bool multiface : {false, true}) {
    Rng rng(multiface ? 77 : 78);
    Nees nees;
    for (int scene = 0; scene < 60; ++scene) {
      auto [ego, leader] = random_pair(rng, multiface);
      WindowPoseEstimatorOptions o;
      o.snapshot = false;
      WindowPoseEstimator est(ego.config, o);
      nees.add_one_per_second(run(ego, {leader}, 3.05, est, &rng, &noise, kCompassWhite, kCompassBias), ego, leader);
    }
    nees.expect_mean_within(kNeesLow, kNeesHigh, 100, multiface ? "multiface" : "single");
  }
}

// A receiver noisier than its model: the readings are drawn with 5 symbols averaged where the
// model assumes 12, so their variance is 12 / 5 = 2.4 times the model's. The fits' chi-square per
// degree of freedom is then ~2.4 (below the publication gate of 4), and their errors' variance
// 2.4 times the fits' own covariance: unscaled, the mean NEES would be ~2 x 2.4 = 4.8 (measured
// 4.9 multiface, 3.6 single, whose fits also rest on the compass prior, which the misweight does
// not touch). The published covariance is scaled by the variance factor's lower bound (2.4 -
// 2 sqrt(2 / dof) = 2.1-2.3 at the windows' 40-175 degrees of freedom): measured 2.2 and 1.7.
// The band is the night-shot test's; the same draws without the scaling must fall above it,
// which shows the noise is misweighted enough for the band to tell.
TEST(WindowPoseEstimator, AReceiverNoisierThanItsModelPublishesItsCovarianceScaledByTheChiSquare) {
  constexpr double kNeesLow = 1.2, kNeesHigh = 3.0;
  constexpr double kCompassWhite = 0.0, kCompassBias = 0.008726646259971648;  // 0.5 deg
  constexpr int kSimulatedSymbols = 5;
  ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  ASSERT_EQ(noise.averaged_symbols, 12);
  noise.averaged_symbols = kSimulatedSymbols;
  for (const bool multiface : {false, true}) {
    Rng rng(multiface ? 87 : 88);
    Nees scaled, unscaled;
    for (int scene = 0; scene < 60; ++scene) {
      auto [ego, leader] = random_pair(rng, multiface);
      WindowPoseEstimatorOptions o;
      o.snapshot = false;
      WindowPoseEstimator with(ego.config, o);
      o.scale_covariance_by_chi2 = false;
      WindowPoseEstimator without(ego.config, o);
      Rng again = rng;  // the same readings for both
      scaled.add_one_per_second(run(ego, {leader}, 3.05, with, &rng, &noise, kCompassWhite, kCompassBias), ego, leader);
      unscaled.add_one_per_second(run(ego, {leader}, 3.05, without, &again, &noise, kCompassWhite, kCompassBias), ego, leader);
    }
    const std::string what = multiface ? "multiface" : "single";
    scaled.expect_mean_within(kNeesLow, kNeesHigh, 100, what);
    ASSERT_GT(unscaled.n, 0);
    const double unscaled_mean = unscaled.sum / unscaled.n;
    ::testing::Test::RecordProperty("mean_nees_unscaled_" + what, std::to_string(unscaled_mean));
    EXPECT_GT(unscaled_mean, kNeesHigh) << what << ": unscaled, the misweight must show";
  }
}

// At highway speed the compass's white noise enters the odometry too: the matcher turns each
// beacon interval's displacement into world axes with the earlier beacon's reading, and the
// window must turn a step back with that same reading (MatchedSample::*_odometry_frame_*). With
// the heading interpolated at the step's start instead, every step keeps a share of two
// readings' noise, (n_k - n_k+1) |d|: ~7 mm per beacon at 30 m/s, which no model carries and
// which the multi-face receiver, locating a car in the next lane to ~1 cm, sees: its mean NEES
// measured 4.9 that way (25 % of the poses outside their 95 % ellipse), 2.0 with each step in
// its beacon's frame (5 %); the single photodiode's (~2.5 cm) 2.5 and 1.9. The band and the
// independence of the samples as in the test above; 0.5 deg of white noise and of bias. The car
// is 6.5-12 m ahead (its tail lights 2-7.5 m ahead of the ego's nose): nearer, the light reaches
// the side faces so steeply that a few fits take the mirror basin, metres off, whose NEES says
// nothing of the covariance. With the vehicles' beacon clocks out of phase with the samples' (as
// on real vehicles), where the samples fall between beacons: 4.5 without the frames, 2.1 with
// them. Every fifth step then crosses a beacon and is split there (the bridge instants of the
// oncoming-car test below); unsplit, that one step keeps the old noise, which here shows little
// (2.05).
TEST(WindowPoseEstimator, AtHighwaySpeedWithCompassWhiteNoiseTheWindowErrorIsConsistentWithItsReportedCovariance) {
  constexpr double kNeesLow = 1.2, kNeesHigh = 3.0;
  const double compass = deg_to_rad(0.5);
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  for (const bool in_phase : {true, false}) {
    for (const bool multiface : {false, true}) {
      SCOPED_TRACE(in_phase ? "beacons in phase with the samples" : "beacon clocks out of phase");
      Rng rng((multiface ? 177 : 178) + (in_phase ? 0 : 10));
      std::uniform_real_distribution<double> u(0.0, 1.0);
      Nees nees;
      for (int scene = 0; scene < 50; ++scene) {
        auto ego = random_pair(rng, multiface).first;
        ego.motion.speed = 25.0 + 10.0 * u(rng);
        ego.motion.yaw_rate = -0.01 + 0.02 * u(rng);
        Vehicle other = v2vlp::test::next_lane(ego, 2, 6.5 + 5.5 * u(rng));
        if (!in_phase) {
          ego.beacon_offset_s = 0.013;
          other.beacon_offset_s = 0.031;
        }
        WindowPoseEstimatorOptions o;
        o.snapshot = false;
        WindowPoseEstimator est(ego.config, o);
        nees.add_one_per_second(run(ego, {other}, 3.05, est, &rng, &noise, compass, compass), ego, other);
      }
      nees.expect_mean_within(kNeesLow, kNeesHigh, 100,
                              std::string(multiface ? "multiface" : "single") + (in_phase ? "" : "_out_of_phase"));
    }
  }
}

// A car with tail lights and headlights (1 W at 30 deg, 2 W at 20 deg, at the corners) and a
// receiver at each end: one photodiode, or three faces at -35, 0, +35 deg about each axis (the
// demo's fleets).
VehicleConfig car_with_lights_and_receivers(std::uint32_t id, bool multiface) {
  VehicleConfig v;
  v.station_id = id;
  const double tail = Emitter::lambertian_order_from_half_angle(deg_to_rad(30.0));
  const double head = Emitter::lambertian_order_from_half_angle(deg_to_rad(20.0));
  v.emitters = {{0, Emitter{1.0, tail}, {-2.25, -0.7}, kPi},
                {1, Emitter{1.0, tail}, {-2.25, 0.7}, kPi},
                {2, Emitter{2.0, head}, {2.25, -0.7}, 0.0},
                {3, Emitter{2.0, head}, {2.25, 0.7}, 0.0}};
  const Detector pd = v2vlp::testing::default_photodiode();
  const double face = deg_to_rad(35.0);
  if (multiface)
    v.detectors = {{0, pd, {2.25, 0.0}, -face}, {1, pd, {2.25, 0.0}, 0.0},       {2, pd, {2.25, 0.0}, face},
                   {3, pd, {-2.25, 0.0}, kPi - face}, {4, pd, {-2.25, 0.0}, kPi}, {5, pd, {-2.25, 0.0}, -kPi + face}};
  else
    v.detectors = {{0, pd, {2.25, 0.0}, 0.0}, {1, pd, {-2.25, 0.0}, kPi}};
  return v;
}

// Two cars meeting in opposite lanes: the ego's front receiver sees the other's headlights, then
// nothing while they pass side by side (a few tenths of a second), then its rear receiver sees
// the tail lights. The odometry across that gap spans several beacon intervals, each turned into
// world axes by its own compass reading; split at the beacons (MatchedSample::tx_beacons), each
// part goes back into its own beacon's frame. Turned back as one step by the yaw interpolated at
// its start, the gap's steps kept the white noise of every reading in it, unmodelled: the first
// windows after the gap then measured a mean NEES of 24 (one photodiode) and 62 (three faces);
// split, 1.8 and 1.8.
// One pose per scene, the first behind the ego within 10 m, whose window holds the gap: the
// band and its reasoning as in the tests above, over 60 independent scenes.
TEST(WindowPoseEstimator, AfterTheLightGapOfMeetingAnOncomingCarTheWindowErrorIsConsistentWithItsReportedCovariance) {
  constexpr double kNeesLow = 1.2, kNeesHigh = 3.0;
  const double compass = deg_to_rad(0.5);
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  for (const bool multiface : {false, true}) {
    Rng rng(multiface ? 277 : 278);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Nees nees;
    for (int scene = 0; scene < 60; ++scene) {
      Vehicle ego, other;
      ego.config = car_with_lights_and_receivers(1, multiface);
      other.config = car_with_lights_and_receivers(2, multiface);
      ego.motion.yaw0 = -kPi + 2.0 * kPi * u(rng);
      ego.motion.speed = 8.0 + 6.0 * u(rng);
      // 25-35 m ahead in the lane to the left (2.8-3.6 m), coming the other way at 8-14 m/s.
      other.motion.p0 = Pose2{Eigen::Vector2d::Zero(), ego.motion.yaw0}.to_world(
          Eigen::Vector2d(25.0 + 10.0 * u(rng), 2.8 + 0.8 * u(rng)));
      other.motion.yaw0 = wrap_pi(ego.motion.yaw0 + kPi);
      other.motion.speed = 8.0 + 6.0 * u(rng);
      WindowPoseEstimatorOptions o;
      o.snapshot = false;
      WindowPoseEstimator est(ego.config, o);
      const Stream r = run(ego, {other}, 4.0, est, &rng, &noise, compass, compass);
      for (const auto& p : only(r.poses, "window")) {
        const RelativeState t = truth(ego, other, p.time_s);
        if (p.status != "ok" || t.position.x() >= 0.0 || t.position.norm() > 10.0) continue;
        nees.add(p, t);
        break;
      }
    }
    nees.expect_mean_within(kNeesLow, kNeesHigh, 50, multiface ? "multiface" : "single");
  }
}

// A queue: a multi-face receiver 3 m behind a car, both creeping at 1 m/s, every beacon's
// displacement off by the odometry noise (1 mm per axis per beacon). The receiver resolves
// the odometry's random walk; when the beacons declare their displacement noise the window models
// it and publishes; when they declare it as exact, many fits fail the chi-square (poor_fit): the
// near-queue gap of the urban demo before the walk was modelled.
TEST(WindowPoseEstimator, AQueueWithNoisyOdometryIsPublishedWhenTheBeaconsDeclareTheirDisplacementNoise) {
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  const double declared = odometry.odometry_sigma_m(0.05);
  std::map<bool, EstimatorStats> stats;
  std::map<bool, std::vector<double>> errors;
  for (const bool declare : {true, false}) {
    Rng rng(5);
    for (int scene = 0; scene < 10; ++scene) {
      Vehicle ego, leader;
      ego.config = v2vlp::testing::car_with_front_receiver(1, true);
      leader.config = v2vlp::testing::car_with_tail_lights(2);
      ego.motion = Motion{{0, 0}, 0.4 * scene, 1.0, 0.0};
      leader.motion = Motion{Pose2{Eigen::Vector2d::Zero(), 0.4 * scene}.to_world(Eigen::Vector2d(7.5, 0.3 * (scene % 3 - 1))),
                             0.4 * scene, 1.0, 0.0};
      WindowPoseEstimatorOptions o;
      o.snapshot = false;
      WindowPoseEstimator est(ego.config, o);
      const Stream r = run(ego, {leader}, 3.05, est, &rng, &noise, 0.0, 0.0, 0.05, &odometry, declare ? declared : 0.0);
      stats[declare] += r.stats;
      for (const auto& p : only(r.poses, "window"))
        errors[declare].push_back((p.position_body - truth(ego, leader, p.time_s).position).norm());
    }
  }
  const EstimatorStats& d = stats[true];
  const EstimatorStats& x = stats[false];
  ASSERT_GT(d.fits, 200u);
  // Declared: the chi-square test passes as it should for ~all windows (4 per degree of freedom
  // is far outside 1 +- sqrt(2/dof) for a correct model): 5 % leaves room for the first windows.
  EXPECT_LE(d.poor_fit, d.fits / 20) << d.poor_fit << " of " << d.fits;
  EXPECT_GE(d.solved, d.fits * 9 / 10) << d.solved << " of " << d.fits;
  // Undeclared: the walk is several sigmas of the light over the window; a quarter of the fits
  // fail here (the walks that wander farthest), 1 in 8 is the floor asserted.
  EXPECT_GE(x.poor_fit, x.fits / 8) << x.poor_fit << " of " << x.fits;
  // The published poses: millimetres (the bound is ~0.5 mm; the modal model of the walk leaves
  // the spread ~1.6x the bound, WindowOdometryNoise); 5 mm at the 95th percentile is 10 bounds.
  std::vector<double>& e = errors[true];
  ASSERT_FALSE(e.empty());
  std::sort(e.begin(), e.end());
  const double p95 = e[e.size() * 95 / 100];
  std::printf("declared: %llu of %llu fits published, %llu poor; undeclared: %llu poor of %llu; p95 error %.3g m\n",
              static_cast<unsigned long long>(d.solved), static_cast<unsigned long long>(d.fits),
              static_cast<unsigned long long>(d.poor_fit), static_cast<unsigned long long>(x.poor_fit),
              static_cast<unsigned long long>(x.fits), p95);
  EXPECT_LT(p95, 0.005);
}

// A queue seen by one photodiode: the ego approaches a standing car and stops 2.5 m behind it.
// Standing, two tail lights give nearly the same readings at a 0.65 m gap (their Lambertian
// lobes and the photodiode's cosine trade range against bearing), so the fit has two minima. A
// passing reflection (the readings 30 % high for 0.3 s) makes the windows that hold it fail the
// chi-square, and the fits after it start from scratch. The nearer mirror has larger gradients
// and so takes more of the odometry remainder's noise, which lowers its chi-square by itself:
// ranked by chi-square it won 111 of these 336 poses; ranked by the likelihood (the noise's size
// counted), none.
TEST(WindowPoseEstimator, AQueueKeepsItsTrueRangeAfterAGlitchDespiteTheNearerMirror) {
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  constexpr double kStop = 4.0, kGlitchFrom = 6.0, kGlitchTo = 6.3, kEnd = 10.05;
  constexpr int kQueues = 12;
  const auto glitch = [&](double t, std::uint32_t /*led*/, double rss) {
    return t >= kGlitchFrom && t < kGlitchTo ? 1.3 * rss : rss;
  };
  int wrong = 0, after = 0, glitch_rejected = 0;
  Rng rng(31);
  for (int q = 0; q < kQueues; ++q) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vehicle ego, leader;
    ego.config = v2vlp::testing::car_with_front_receiver(1, false);
    leader.config = v2vlp::testing::car_with_tail_lights(2);
    const double yaw = kPi * u(rng), lateral = 0.1 * u(rng);
    leader.motion = Motion{{0, 0}, yaw, 0.0, 0.0};
    // From 15 m centre to centre at 2 m/s for 4 s: standing 7 m behind (a 2.5 m gap).
    ego.motion = Motion{Pose2{Eigen::Vector2d::Zero(), yaw}.to_world(Eigen::Vector2d(-15.0, lateral)), yaw, 2.0, 0.0, kStop};
    WindowPoseEstimatorOptions o;
    o.snapshot = false;
    WindowPoseEstimator est(ego.config, o);
    const Stream r = run(ego, {leader}, kEnd, est, &rng, &noise, deg_to_rad(0.5), deg_to_rad(0.5), 0.05, &odometry,
                         odometry.odometry_sigma_m(0.05), glitch);
    glitch_rejected += static_cast<int>(r.stats.poor_fit);
    for (const auto& p : only(r.poses, "window")) {
      if (p.time_s < kGlitchTo + 1.0) continue;  // windows clear of the glitch
      ++after;
      // The mirror is 1.85 m nearer; 0.5 m (the estimator's ambiguity separation) tells them apart.
      if ((p.position_body - truth(ego, leader, p.time_s).position).norm() > 0.5) ++wrong;
    }
  }
  std::printf("after the glitch: %d of %d poses at the mirror; %d windows refused as poor fits\n", wrong, after,
              glitch_rejected);
  ASSERT_GT(glitch_rejected, kQueues * 5) << "the glitch should break the warm start";
  ASSERT_GT(after, kQueues * 20);
  EXPECT_EQ(wrong, 0);
}

// The relative compass bias is learnt from turns, but not from a window the model does not
// explain: there the light's heading is off by more than its information says, and a learner fed
// with it keeps the error at a confidence it does not have (WindowPoseEstimatorOptions::
// bias_learning_max_chi2_sigmas). Both cars turn at 0.2 rad/s, 10 m apart, with 0.5 deg of white
// compass noise and no bias; for 2 s one tail light's readings are 5 % high (a reflection off a
// wet road), and the windows that hold its edges fit several sigmas worse than their noise (the
// 1 s windows wholly inside it absorb most of it in their pose). The learner's updates are
// seen from on_fit, which runs before each fit's own: the bias that the next fit reports was left
// by this one.
TEST(WindowPoseEstimator, LearnsTheCompassBiasOnlyFromWindowsThatExplainTheirReadings) {
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  constexpr double kGlitchFrom = 3.0, kGlitchTo = 5.0, kEnd = 12.05, kFactor = 1.05, kGate = 2.0;
  constexpr std::uint32_t kReflectedLed = 1;
  const auto reflection = [&](double t, std::uint32_t led, double rss) {
    return t >= kGlitchFrom && t < kGlitchTo && led == kReflectedLed ? kFactor * rss : rss;
  };
  Vehicle ego, leader;
  ego.config = v2vlp::testing::car_with_front_receiver(1, false);
  leader.config = v2vlp::testing::car_with_tail_lights(2);
  ego.motion = Motion{{0, 0}, 0.0, 10.0, 0.2};
  leader.motion = Motion{ego.motion.at(1.0).position, ego.motion.at(1.0).yaw, 10.0, 0.2};  // 1 s ahead on the bend
  struct Fit {
    double chi2_sigmas, bias_before;
  };
  // Learnt from: the fits after which the bias changed, by their chi-square's distance from its
  // expectation in standard deviations.
  std::map<bool, std::vector<double>> learnt_from;
  for (const bool gated : {true, false}) {
    Rng rng(12);
    std::vector<Fit> fits;
    WindowPoseEstimatorOptions o;
    o.snapshot = false;
    o.bias_learning_max_chi2_sigmas = gated ? kGate : std::numeric_limits<double>::infinity();
    const WindowPoseEstimator* self = nullptr;
    o.on_fit = [&](const WindowFitReport& f) {
      const double dof = f.result.degrees_of_freedom;
      fits.push_back({(f.result.chi2 - dof) / std::sqrt(2.0 * dof), self->heading_bias_rad(2).value_or(0.0)});
    };
    WindowPoseEstimator est(ego.config, o);
    self = &est;
    run(ego, {leader}, kEnd, est, &rng, &noise, deg_to_rad(0.5), 0.0, 0.05, nullptr, 0.0, reflection);
    for (std::size_t i = 0; i + 1 < fits.size(); ++i)
      if (fits[i + 1].bias_before != fits[i].bias_before) learnt_from[gated].push_back(fits[i].chi2_sigmas);
    std::printf("%s: learnt from %zu of %zu windows, final bias %.3f deg (truth 0)\n", gated ? "gated" : "ungated",
                learnt_from[gated].size(), fits.size(), rad_to_deg(fits.back().bias_before));
  }
  // The turn teaches the bias about once per window length (11 s here).
  ASSERT_GE(learnt_from[true].size(), 5u);
  for (const double z : learnt_from[true]) EXPECT_LE(z, kGate);
  // Without the rule the learner takes some of the reflection's windows: the scene tests the rule.
  EXPECT_TRUE(std::any_of(learnt_from[false].begin(), learnt_from[false].end(), [](double z) { return z > kGate; }));
}

TEST(WindowPoseEstimator, TwoTailLightsSeenByAMultiFaceReceiverGiveSnapshotPosesFromOneInstant) {
  Rng rng(5);
  int snapshots = 0;
  for (int scene = 0; scene < 20; ++scene) {
    auto [ego, leader] = random_pair(rng, /*multiface=*/true);
    WindowPoseEstimator est(ego.config);
    const Stream r = run(ego, {leader}, 1.0, est);
    for (const auto& p : only(r.poses, "snapshot")) {
      if (p.status != "ok") continue;
      EXPECT_NEAR((p.position_body - truth(ego, leader, p.time_s).position).norm(), 0.0, kSnapshotTolerance)
          << "scene " << scene << " t=" << p.time_s;
      ++snapshots;
    }
  }
  // One per update period (10 Hz over 1 s) and scene, when the lights are in view.
  EXPECT_GE(snapshots, 20 * 8);
}

// The service tracks: each window and each snapshot starts from the neighbour's previous result
// carried by the odometry (WindowEstimator::update), and falls back to the full search when that
// is not the new minimum. Tracked fits must give what the full search of the same problem gives.
// The fast path stops within 1e-2 sd of the minimum (see localization's tracking tests), and a
// minimum the full search finds elsewhere (another basin) would be off by many sd.
constexpr double kTrackedTolSd = 1e-2;

TEST(WindowPoseEstimator, TrackedWindowsAndSnapshotsGiveWhatTheFullSearchGivesUnderNoise) {
  const ShotThermalParams noise = WindowPoseEstimatorOptions::default_receiver_noise();
  constexpr double kCompassWhite = 0.008726646259971648, kCompassBias = 0.008726646259971648;  // 0.5 deg
  Rng rng(91);
  std::map<std::string, int> fits, tracked, compared, other_minimum;
  for (int scene = 0; scene < 16; ++scene) {
    auto [ego, leader] = random_pair(rng, /*multiface=*/true);
    WindowPoseEstimatorOptions o;
    o.on_fit = [&](const WindowFitReport& f) {
      ++fits[f.method];
      if (!f.result.tracked) return;
      // Every third tracked fit is redone by the full search (which costs ~20 tracked updates):
      // about a hundred of each kind, fast enough under the sanitizers too.
      if (tracked[f.method]++ % 3 != 0) return;
      const auto full = f.solver.estimate(f.problem);
      if (full.status != WindowEstimator::Status::ok) return;
      const double sd_x = std::sqrt(full.covariance(0, 0)), sd_y = std::sqrt(full.covariance(1, 1));
      const Eigen::Vector2d d = f.result.state.position - full.state.position;
      ++compared[f.method];
      if (std::abs(d.x()) > kTrackedTolSd * sd_x || std::abs(d.y()) > kTrackedTolSd * sd_y) {
        ++other_minimum[f.method];
        ADD_FAILURE() << f.method << " scene " << scene << " t=" << f.time_s << ": tracked " << f.result.state.position.transpose()
                      << ", full search " << full.state.position.transpose() << " (sd " << sd_x << ", " << sd_y << ")";
      }
    };
    WindowPoseEstimator est(ego.config, o);
    run(ego, {leader}, 3.0, est, &rng, &noise, kCompassWhite, kCompassBias);
  }
  // The fast path must also be what runs: ~75 % of the fits of either kind track here (the first
  // of each scene and the fits after a fallback do not). A carry that misses the vehicles' turn
  // (the heading change's sign flipped) tracks 45 % of the snapshots.
  constexpr double kMinTrackedShare = 0.65;
  for (const char* method : {"window", "snapshot"}) {
    EXPECT_GE(tracked[method], kMinTrackedShare * fits[method]) << method;
    EXPECT_GE(compared[method], 100) << method;
    EXPECT_EQ(other_minimum[method], 0) << method;
  }
}

TEST(WindowPoseEstimator, AOnePhotodiodeReceiverSeeingTwoLightsMakesNoSnapshot) {
  // Two readings per instant for three unknowns: the snapshot needs min_snapshot_readings = 3.
  Rng rng(6);
  auto [ego, leader] = random_pair(rng, /*multiface=*/false);
  WindowPoseEstimator est(ego.config);
  const Stream r = run(ego, {leader}, 1.5, est);
  EXPECT_TRUE(only(r.poses, "snapshot").empty());
  EXPECT_FALSE(only(r.poses, "window").empty());
}

TEST(WindowPoseEstimator, ANeighbourThatLeavesStopsProducingPosesAndIsForgotten) {
  Rng rng(8);
  auto [ego, leader] = random_pair(rng, /*multiface=*/true);
  leader.visible_until_s = 1.5;
  // A second leader in the next lane, 3.5 m to the left, seen throughout.
  Vehicle other = leader;
  other.config = v2vlp::testing::car_with_tail_lights(3);
  other.motion.p0 = Pose2{leader.motion.p0, ego.motion.yaw0}.to_world(Eigen::Vector2d(2.0, 3.0));
  other.visible_until_s = 1e300;
  WindowPoseEstimator est(ego.config);
  const Stream r = run(ego, {leader, other}, 3.0, est);
  int before = 0, other_after = 0;
  for (const auto& p : r.poses) {
    if (p.neighbour_station_id == 2) {
      EXPECT_LE(p.time_s, 1.5 + 1e-9) << p.method;
      ++before;
    } else if (p.time_s > 2.0) {
      ++other_after;
    }
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(other_after, 0);
  EXPECT_EQ(r.neighbours_at_end, std::vector<std::uint32_t>{3});
}

// The service ends a neighbour's stream (it left, its beacons stopped, its clock restarted):
// forget() drops its state at once, and its next samples start afresh (no warm start, no learned
// bias, no "stale" for samples older than what was forgotten).
TEST(WindowPoseEstimator, ForgetsANeighbourOnRequestAndTakesItsNextSamplesAsAFreshNeighbours) {
  Rng rng(8);
  auto [ego, leader] = random_pair(rng, /*multiface=*/true);
  const auto events = test::drive_events(ego, {leader}, 2.0);
  FrameMatcher matcher(ego.config, {}, {});
  std::vector<MatchedSample> matched;
  for (const auto& e : events)
    for (auto& m : e.beacon ? matcher.add_beacon(e.b) : matcher.add_sample(e.p)) matched.push_back(m);
  WindowPoseEstimator est(ego.config);
  std::size_t k = 0;
  for (; k < matched.size() && matched[k].time_s < 1.0; ++k) est.add(matched[k]);
  ASSERT_EQ(est.neighbours(), std::vector<std::uint32_t>{2});
  est.forget(2);
  EXPECT_TRUE(est.neighbours().empty());
  EXPECT_FALSE(est.heading_bias_rad(2));
  // Back to earlier samples (a restarted clock): not stale, a fresh neighbour's window.
  int poses = 0;
  for (std::size_t j = 0; j < matched.size(); ++j) poses += static_cast<int>(est.add(matched[j]).size());
  EXPECT_EQ(est.stats().stale, 0u);
  EXPECT_GT(poses, 0);
  est.reset();
  EXPECT_TRUE(est.neighbours().empty());
}

TEST(TwoSampleEstimator, ForgetsTheLinksOfANeighbourOnRequest) {
  TwoSampleEstimator est;
  MatchedSample s;
  s.tx_station_id = 2;
  est.add(s);
  s.tx_station_id = 3;
  est.add(s);
  EXPECT_EQ(est.links(), 2u);
  est.forget(2);
  EXPECT_EQ(est.links(), 1u);
  est.reset();
  EXPECT_EQ(est.links(), 0u);
}

TEST(WindowPoseEstimator, PublishesAtMostOnceEveryUpdatePeriodPerNeighbourAndMethod) {
  Rng rng(9);
  for (const double period : {0.1, 0.25}) {
    auto [ego, leader] = random_pair(rng, /*multiface=*/true);
    WindowPoseEstimatorOptions o;
    o.update_period_s = period;
    WindowPoseEstimator est(ego.config, o);
    constexpr double kDuration = 3.0;
    const Stream r = run(ego, {leader}, kDuration, est);
    for (const std::string method : {"window", "snapshot"}) {
      const auto poses = only(r.poses, method);
      for (std::size_t i = 1; i < poses.size(); ++i)
        EXPECT_GE(poses[i].time_s - poses[i - 1].time_s, period - 1e-6) << method << " period " << period;
      // Samples at 100 Hz: an update on the first instant at or after each period boundary, every
      // one of which is published in these well-lit scenes (the first windows are too short).
      EXPECT_GE(static_cast<double>(poses.size()), kDuration / period - 3) << method << " period " << period;
      EXPECT_LE(static_cast<double>(poses.size()), kDuration / period + 1) << method << " period " << period;
    }
    // Every fit is one of the counted outcomes.
    const EstimatorStats& s = r.stats;
    EXPECT_EQ(s.fits, s.solved + s.degenerate + s.not_converged + s.no_observations + s.poor_fit + s.uncertain);
  }
}

// The beacon lists come from the matcher; a caller of the estimator that fills them badly (out
// of order, outside [beacons_since_s, time_s), non-finite) gets the steps without bridges, as
// if it had sent none: the same poses as a stream with the lists cleared.
TEST(WindowPoseEstimator, IgnoresMalformedBeaconListsAsIfThereWereNone) {
  Rng rng(12);
  const auto pair = random_pair(rng, /*multiface=*/true);
  const Vehicle& ego = pair.first;  // not a structured binding: the lambda below captures it
  v2vlp::test::DriveNoise noise;
  noise.compass_white = deg_to_rad(0.5);
  const auto events = v2vlp::test::drive_events(ego, {pair.second}, 2.0, noise, &rng);
  const auto poses = [&](const std::function<void(MatchedSample&)>& edit) {
    FrameMatcher matcher(ego.config, {}, {});
    WindowPoseEstimator est(ego.config);
    std::vector<RelativePoseEstimate> out;
    for (const auto& e : events)
      for (auto m : e.beacon ? matcher.add_beacon(e.b) : matcher.add_sample(e.p)) {
        edit(m);
        for (auto& p : est.add(m)) out.push_back(std::move(p));
      }
    return out;
  };
  const auto none = poses([](MatchedSample& m) {
    m.beacons_since_s = std::numeric_limits<double>::quiet_NaN();
    m.tx_beacons.clear();
    m.rx_beacons.clear();
  });
  int edited = 0;
  const auto malformed = poses([&](MatchedSample& m) {
    if (m.tx_beacons.empty() && m.rx_beacons.empty()) return;
    ++edited;
    auto& list = m.tx_beacons.empty() ? m.rx_beacons : m.tx_beacons;
    switch (edited % 3) {
      case 0: list.push_back(list.front()); break;  // out of order
      case 1: list.back().time_s = m.time_s; break;  // not before the sample
      default: list.front().yaw = std::numeric_limits<double>::quiet_NaN();
    }
  });
  ASSERT_GT(edited, 20);
  ASSERT_EQ(malformed.size(), none.size());
  ASSERT_GT(none.size(), 10u);
  for (std::size_t i = 0; i < none.size(); ++i) {
    EXPECT_EQ(malformed[i].time_s, none[i].time_s) << i;
    EXPECT_EQ(malformed[i].position_body, none[i].position_body) << i;
  }
}

TEST(WindowPoseEstimator, CountsNonFiniteAndStaleSamplesWithoutPublishing) {
  const VehicleConfig ego = v2vlp::testing::car_with_front_receiver(1, true);
  const VehicleConfig nb = v2vlp::testing::car_with_tail_lights(2);
  WindowPoseEstimator est(ego);
  MatchedSample m;
  m.rx_station_id = 1;
  m.tx_station_id = 2;
  m.detector = ego.detectors.front();
  m.emitter = nb.emitters.front();
  m.rss_w = 1e-7;
  m.rx_segment = m.tx_segment = 1;
  m.time_s = 1.0;
  EXPECT_TRUE(est.add(m).empty());
  m.time_s = 1.01;
  EXPECT_TRUE(est.add(m).empty());
  m.time_s = 1.0;  // the instant at 1.0 s is complete
  EXPECT_TRUE(est.add(m).empty());
  EXPECT_EQ(est.stats().stale, 1u);
  m.time_s = 1.02;
  m.rss_w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(est.add(m).empty());
  m.rss_w = 1e-7;
  m.rx_yaw = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(est.add(m).empty());
  EXPECT_EQ(est.stats().invalid, 2u);
  EXPECT_EQ(est.stats().samples, 5u);
}

TEST(WindowPoseEstimator, InvalidOptionsThrowNamingTheField) {
  const VehicleConfig ego = v2vlp::testing::car_with_front_receiver(1, false);
  auto expect_throw = [&](WindowPoseEstimatorOptions o, const std::string& field) {
    try {
      WindowPoseEstimator e(ego, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  WindowPoseEstimatorOptions o;
  o.window_s = 0.0;
  expect_throw(o, "window_s");
  o = {};
  o.update_period_s = std::numeric_limits<double>::quiet_NaN();
  expect_throw(o, "update_period_s");
  o = {};
  o.min_snapshot_readings = 1;
  expect_throw(o, "min_snapshot_readings");
  o = {};
  o.min_window_readings = 0;
  expect_throw(o, "min_window_readings");
  o = {};
  o.compass_white_sigma_rad = -1.0;
  expect_throw(o, "compass_white_sigma_rad");
  o = {};
  o.max_chi2_per_dof = std::numeric_limits<double>::infinity();
  expect_throw(o, "max_chi2_per_dof");
  o = {};
  o.bias_learning_max_chi2_sigmas = std::numeric_limits<double>::quiet_NaN();
  expect_throw(o, "bias_learning_max_chi2_sigmas");
  o = {};
  o.bias_learning_max_chi2_sigmas = std::numeric_limits<double>::infinity();  // learns from every window
  EXPECT_NO_THROW(WindowPoseEstimator(ego, o));
  o = {};
  o.covariance_chi2_allowance_sigmas = std::numeric_limits<double>::quiet_NaN();
  expect_throw(o, "covariance_chi2_allowance_sigmas");
  o = {};
  o.covariance_chi2_allowance_sigmas = -1.0;
  expect_throw(o, "covariance_chi2_allowance_sigmas");
  o = {};
  o.receiver_noise.bandwidth_hz = -1.0;
  expect_throw(o, "bandwidth");
  VehicleConfig blind = ego;
  blind.detectors.clear();
  EXPECT_THROW(WindowPoseEstimator{blind}, std::invalid_argument);
}

TEST(CompositeEstimator, PublishesTheTwoSampleAndTheWindowMethodsSideBySide) {
  // Seed 000's rig: vehicles that turn in place about their front sensors, so that the
  // two-sample pairs hold; the windowed estimator sees the same matched samples.
  const test::Scenario s = test::facing_pair();
  const VehicleConfig& ego = s.vehicles[0].config;
  std::vector<std::unique_ptr<PoseEstimator>> list;
  list.push_back(std::make_unique<TwoSampleEstimator>());
  list.push_back(std::make_unique<WindowPoseEstimator>(ego));
  CompositeEstimator est(std::move(list));
  FrameMatcher matcher(ego, {}, {});
  std::map<std::string, int> methods;
  std::uint64_t poses = 0;
  auto feed = [&](const std::vector<MatchedSample>& matched) {
    for (const auto& m : matched)
      for (const auto& p : est.add(m)) {
        ++methods[p.method];
        ++poses;
      }
  };
  const auto beacons = s.beacons();
  std::size_t b = 0;
  std::uint64_t fed = 0;
  for (const auto& x : s.samples()) {
    while (b < beacons.size() && beacons[b].time_s <= x.time_s) feed(matcher.add_beacon(beacons[b++]));
    if (x.rx_station_id != ego.station_id) continue;
    feed(matcher.add_sample(x));
  }
  fed = matcher.stats().samples_matched;
  EXPECT_GT(methods["rx_rotation"], 0);
  EXPECT_GT(methods["tx_rotation"], 0);
  EXPECT_GT(methods["window"], 0);
  const EstimatorStats st = est.stats();
  EXPECT_EQ(st.samples, fed);  // counted once, not once per estimator
  EXPECT_EQ(st.solved, poses);
  EXPECT_GT(st.fits, 0u);
  EXPECT_GT(st.unpaired + st.moved, 0u);
  EXPECT_THROW(CompositeEstimator({}), std::invalid_argument);
}

}  // namespace
}  // namespace window_pose_estimator_test
