#include "v2vlp/participants/estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <random>

#include "drive.hpp"
#include "rotation_scenario.hpp"
#include "v2vlp/localization/angles.hpp"

namespace estimator_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;

// Noiseless readings and headings that are exact at every beacon (turns start and end on beacon
// times, constant rates in between, so linear interpolation is exact too): the two-sample closed
// forms and TOMS 748 give ~1e-9 m; 1e-6 m leaves room for ill-conditioned draws and is still far
// below anything a real sensor resolves.
constexpr double kPoseTolerance = 1e-6;
constexpr double kYawTolerance = 1e-9;
// centre_to_centre is two rotations and three additions of metre-sized vectors.
constexpr double kConversionTolerance = 1e-12;

struct RunResult {
  std::vector<RelativePoseEstimate> poses;
  std::map<std::uint32_t, EstimatorStats> stats;  // per ego
  std::map<std::uint32_t, InputStats> input;
};

// Feeds a scenario's beacons and samples, in time order, to one matcher + estimator per vehicle.
RunResult run(const test::Scenario& s, TwoSampleEstimatorOptions options = {}) {
  std::map<std::uint32_t, std::pair<FrameMatcher, TwoSampleEstimator>> per_vehicle;
  for (const auto& v : s.vehicles)
    per_vehicle.emplace(std::piecewise_construct, std::forward_as_tuple(v.config.station_id),
                        std::forward_as_tuple(FrameMatcher(v.config, {}, {}), TwoSampleEstimator(options)));
  RunResult r;
  auto feed = [&](std::uint32_t ego, const std::vector<MatchedSample>& matched) {
    for (const auto& m : matched)
      for (auto& p : per_vehicle.at(ego).second.add(m)) r.poses.push_back(p);
  };
  const auto beacons = s.beacons();
  const auto samples = s.samples();
  std::size_t b = 0;
  for (const auto& sample : samples) {
    while (b < beacons.size() && beacons[b].time_s <= sample.time_s) {
      for (auto& [id, pv] : per_vehicle) feed(id, pv.first.add_beacon(beacons[b]));
      ++b;
    }
    feed(sample.rx_station_id, per_vehicle.at(sample.rx_station_id).first.add_sample(sample));
  }
  for (auto& [id, pv] : per_vehicle) {
    r.stats[id] = pv.second.stats();
    r.input[id] = pv.first.stats();
  }
  return r;
}

TEST(CentreToCentre, RecoversTheNeighbourCentreInTheEgoBodyFrameFromAnyMountsAndHeadings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), yaw(-kPi, kPi), mount(-2.5, 2.5);
  for (int i = 0; i < 5000; ++i) {
    const Pose2 rx{{pos(rng), pos(rng)}, yaw(rng)}, tx{{pos(rng), pos(rng)}, yaw(rng)};
    MountedEmitter e;
    e.mount = {mount(rng), mount(rng)};
    MountedDetector d;
    d.mount = {mount(rng), mount(rng)};
    const Eigen::Vector2d led_minus_pd = tx.to_world(e.mount) - rx.to_world(d.mount);
    const RelativePoseEstimate p = centre_to_centre(led_minus_pd, e, tx.yaw, d, rx.yaw);
    EXPECT_NEAR((p.position_body - rx.to_body(tx.position)).norm(), 0.0, kConversionTolerance);
    EXPECT_NEAR(angle_diff(p.relative_yaw, tx.yaw - rx.yaw), 0.0, kConversionTolerance);
  }
}

TEST(TwoSampleEstimator, LocalizesBothVehiclesOfTheRotationExperimentFromTheForwardModel) {
  const test::Scenario s = test::facing_pair();
  const RunResult r = run(s);
  std::map<std::pair<std::uint32_t, std::string>, int> by_ego_method;
  int ambiguous = 0;
  for (const auto& p : r.poses) {
    ++by_ego_method[std::make_pair(p.ego_station_id, p.method)];
    if (p.status != "ok") {
      ++ambiguous;
      continue;
    }
    const auto truth = s.truth(p.ego_station_id, p.neighbour_station_id, p.time_s);
    EXPECT_NEAR((p.position_body - truth.position_body).norm(), 0.0, kPoseTolerance)
        << "ego " << p.ego_station_id << " t=" << p.time_s << " " << p.method;
    EXPECT_NEAR(angle_diff(p.relative_yaw, truth.relative_yaw), 0.0, kYawTolerance);
  }
  // Vehicle 1 sees its own photodiode turn (rx) and vehicle 2's light turn (tx), and vice versa.
  for (std::uint32_t ego : {1u, 2u}) {
    EXPECT_GT((by_ego_method[std::make_pair(ego, std::string("rx_rotation"))]), 50) << ego;
    EXPECT_GT((by_ego_method[std::make_pair(ego, std::string("tx_rotation"))]), 50) << ego;
    EXPECT_EQ(r.input.at(ego).rejected_total(), r.input.at(ego).count(RejectReason::unknown_neighbour) +
                                                    r.input.at(ego).count(RejectReason::no_own_heading))
        << ego;
  }
  EXPECT_LT(ambiguous, static_cast<int>(r.poses.size()) / 4);
}

// The facing pair at a random gap (3-15 m) and lateral offset, A around north (the compass wrap),
// B around south, each turning once for 0.7 s at 6..20 deg/s either way: 4.2..14 deg, above
// min_rotation_rad, and the neighbour stays in the 60 deg FoV.
test::Scenario random_turning_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> gap(3.0, 15.0), lateral(-0.25, 0.25), heading(-10.0, 10.0),
      rate(6.0, 20.0), sign(-1.0, 1.0);
  test::Scenario s = test::facing_pair();
  const double g = gap(rng);
  s.vehicles[1].pivot_world = {lateral(rng) * g, g};
  s.vehicles[0].yaw0 = heading_deg_to_yaw(wrap_360(heading(rng)));
  s.vehicles[1].yaw0 = heading_deg_to_yaw(180.0 + heading(rng));
  const double ra = deg_to_rad(rate(rng)) * (sign(rng) < 0 ? -1.0 : 1.0);
  const double rb = deg_to_rad(rate(rng)) * (sign(rng) < 0 ? -1.0 : 1.0);
  s.vehicles[0].turns = {{0.3, 1.0, ra}};
  s.vehicles[1].turns = {{1.5, 2.2, rb}};
  s.duration_s = 2.6;
  return s;
}

TEST(TwoSampleEstimator, MatchesTheTruthOverRandomGeometriesAndTurns) {
  std::mt19937_64 rng(2024);
  int checked = 0;
  for (int draw = 0; draw < 150; ++draw) {
    const test::Scenario s = random_turning_pair(rng);
    const RunResult r = run(s);
    int ok = 0;
    for (const auto& p : r.poses) {
      if (p.status != "ok") continue;
      ++ok;
      const auto truth = s.truth(p.ego_station_id, p.neighbour_station_id, p.time_s);
      ASSERT_NEAR((p.position_body - truth.position_body).norm(), 0.0, kPoseTolerance)
          << "draw " << draw << " ego " << p.ego_station_id << " t=" << p.time_s << " " << p.method;
    }
    EXPECT_GT(ok, 0) << "draw " << draw;
    checked += ok;
  }
  EXPECT_GT(checked, 150 * 20);
}

// The scene turned as a whole changes nothing a vehicle measures but its compass yaws. Turned
// by 90 deg, A faces west and its photodiode's yaw crosses +-pi in every turn: the pairing's
// shortcut (no scan for a partner while the history's unwrapped yaws stay within min_rotation_rad
// of the new sample's) must find the same partners there as on the north-facing original. Same
// poses, to the forward-model tolerance, in the same number.
TEST(TwoSampleEstimator, PairsTheSameSamplesWhenTheSceneIsTurnedAcrossTheYawWrap) {
  std::mt19937_64 rng(2026);
  int compared = 0;
  for (int draw = 0; draw < 40; ++draw) {
    const test::Scenario s = random_turning_pair(rng);
    test::Scenario turned = s;
    const Eigen::Matrix2d quarter = Pose2{Eigen::Vector2d::Zero(), kPi / 2.0}.rotation();
    for (auto& v : turned.vehicles) {
      v.pivot_world = quarter * v.pivot_world;
      v.yaw0 = wrap_pi(v.yaw0 + kPi / 2.0);
    }
    const RunResult a = run(s), b = run(turned);
    ASSERT_EQ(a.poses.size(), b.poses.size()) << "draw " << draw;
    for (std::size_t i = 0; i < a.poses.size(); ++i) {
      EXPECT_EQ(a.poses[i].method, b.poses[i].method) << "draw " << draw << " pose " << i;
      EXPECT_NEAR((a.poses[i].position_body - b.poses[i].position_body).norm(), 0.0, kPoseTolerance)
          << "draw " << draw << " pose " << i;
    }
    compared += static_cast<int>(a.poses.size());
  }
  EXPECT_GT(compared, 40 * 20);
}

TEST(TwoSampleEstimator, MakesNoPairWhenTheRotationMovesTheSensors) {
  test::Scenario s = test::facing_pair();
  s.vehicles[0].pivot_body = Eigen::Vector2d::Zero();  // turns about its centre: the front swings
  s.vehicles[1].turns.clear();
  s.vehicles[0].turns = {{0.5, 2.5, deg_to_rad(10.0)}};
  s.duration_s = 3.0;
  const RunResult r = run(s);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_GT(r.stats.at(1).moved, 0u);
  EXPECT_GT(r.stats.at(2).moved, 0u);
}

TEST(TwoSampleEstimator, MakesNoPairWithoutRotation) {
  test::Scenario s = test::facing_pair();
  for (auto& v : s.vehicles) v.turns.clear();
  s.duration_s = 2.0;
  const RunResult r = run(s);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_GT(r.stats.at(1).unpaired, 0u);
  EXPECT_EQ(r.stats.at(1).solved, 0u);
}

// A neighbour that drives straight along the ray from the ego's photodiode, at 5..25 deg off its
// boresight, its rear light on its axis (so facing the photodiode): the LED -> photodiode vector
// changes along itself, which is the range-change closed form's model exactly. The ego stands
// (waiting at a junction); the neighbour drives away or reverses towards it.
std::pair<test::Vehicle, test::Vehicle> radial_pair(v2vlp::Rng& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  test::Vehicle ego, other;
  ego.config = v2vlp::testing::car_with_front_receiver(1, false);
  other.config = v2vlp::testing::car_with_tail_lights(2, /*brake_light=*/true);
  other.config.emitters.erase(other.config.emitters.begin(), other.config.emitters.begin() + 2);
  other.config.emitters.front().mount = {-2.25, 0.0};
  // Headings anywhere, a quarter of the draws within 1 deg of north (the 359 -> 1 wrap).
  const double heading_deg = u(rng) < 0.25 ? wrap_360(-1.0 + 2.0 * u(rng)) : 360.0 * u(rng);
  ego.motion.yaw0 = heading_deg_to_yaw(heading_deg);
  const double off_axis = deg_to_rad(5.0 + 20.0 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0);
  const double ray = wrap_pi(ego.motion.yaw0 + off_axis);
  const Eigen::Vector2d pd = Pose2{Eigen::Vector2d::Zero(), ego.motion.yaw0}.to_world(Eigen::Vector2d(2.25, 0.0));
  const Eigen::Vector2d dir(std::cos(ray), std::sin(ray));
  const double light_range = 6.0 + 6.0 * u(rng);  // photodiode to LED at t = 0
  other.motion.yaw0 = ray;
  other.motion.p0 = pd + (light_range + 2.25) * dir;  // the LED sits 2.25 m behind the centre
  other.motion.speed = (u(rng) < 0.5 ? -1.0 : 1.0) * (1.0 + 1.5 * u(rng));  // 2.5 s: at most 6.25 m nearer
  return {ego, other};
}

// Noiseless, exactly radial: the fixed point's first step is exact, so the closed form's 1e-9 m.
TEST(TwoSampleEstimator, RangeChangePairsRecoverARadialApproachOrRetreatWithoutAnyTurn) {
  v2vlp::Rng rng(77);
  int poses = 0, ambiguous = 0;
  for (int draw = 0; draw < 300; ++draw) {
    const auto [ego, other] = radial_pair(rng);
    TwoSampleEstimator estimator;
    const test::Stream r = test::run(ego, {other}, 2.5, estimator);
    int here = 0;
    for (const auto& p : r.poses) {
      ASSERT_EQ(p.method, "range_change");
      // The mirror bearing may pass too ("ambiguous"), but the model ranks the truth first.
      if (p.status != "ok") ++ambiguous;
      const auto truth = test::truth(ego, other, p.time_s);
      ASSERT_NEAR((p.position_body - truth.position).norm(), 0.0, kPoseTolerance)
          << "draw " << draw << " t=" << p.time_s;
      ++here;
    }
    // 0.5 m of range change takes at most 0.5 s at >= 1 m/s; then one pose per 0.1 s per link.
    EXPECT_GE(here, 15) << "draw " << draw;
    poses += here;
  }
  EXPECT_GT(poses, 300 * 15);
  std::cout << poses << " poses, " << ambiguous << " ambiguous\n";
}

TEST(TwoSampleEstimator, RangeChangePairsAreOffOrWaitForEnoughRangeChange) {
  v2vlp::Rng rng(78);
  auto [ego, other] = radial_pair(rng);
  TwoSampleEstimatorOptions off;
  off.range_change = false;
  TwoSampleEstimator none(off);
  EXPECT_TRUE(test::run(ego, {other}, 2.5, none).poses.empty());
  // 0.45 m/s: two samples at most max_pair_dt_s (1 s) apart are at most 0.45 m apart in range,
  // below min_range_change_m (0.5 m).
  other.motion.speed = 0.45;
  TwoSampleEstimator slow;
  const test::Stream r = test::run(ego, {other}, 2.5, slow);
  EXPECT_TRUE(r.poses.empty());
  EXPECT_GT(r.stats.unpaired, 0u);
}

constexpr double kFollowingMedianRelativeError = 0.06;
constexpr double kFollowingWorstRelativeError = 0.5;

// A following car with two tail lights beside the axis: the vector from each light turns as the
// gap changes, which the closed form does not model; max_range_change_bearing_rad bounds it.
TEST(TwoSampleEstimator, RangeChangePairsInStraightFollowingStayWithinTheClosedFormsModelError) {
  v2vlp::Rng rng(79);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> relative_errors;
  for (int draw = 0; draw < 300; ++draw) {
    test::Vehicle ego, leader;
    ego.config = v2vlp::testing::car_with_front_receiver(1, false);
    leader.config = v2vlp::testing::car_with_tail_lights(2);
    ego.motion.yaw0 = -kPi + 2.0 * kPi * u(rng);
    ego.motion.speed = 5.0 + 10.0 * u(rng);
    const Pose2 start{Eigen::Vector2d::Zero(), ego.motion.yaw0};
    leader.motion.p0 = start.to_world(Eigen::Vector2d(12.0 + 8.0 * u(rng), -1.0 + 2.0 * u(rng)));
    leader.motion.yaw0 = ego.motion.yaw0;
    leader.motion.speed = ego.motion.speed + (u(rng) < 0.5 ? -1.0 : 1.0) * (1.0 + 2.0 * u(rng));
    TwoSampleEstimator estimator;
    const test::Stream st = test::run(ego, {leader}, 2.5, estimator);
    for (const auto& p : st.poses) {
      const auto truth = test::truth(ego, leader, p.time_s);
      relative_errors.push_back((p.position_body - truth.position).norm() / truth.position.norm());
    }
  }
  ASSERT_GT(relative_errors.size(), 5000u);
  std::sort(relative_errors.begin(), relative_errors.end());
  const double median = relative_errors[relative_errors.size() / 2];
  const double worst = relative_errors.back();
  std::cout << relative_errors.size() << " poses, error / range: median " << median << ", max " << worst << "\n";
  // Not properties of the truth but the closed form's own error on this geometry (measured: a
  // median of 4.6 % and at most 42 % of the range over 12,949 poses), with a margin: near the
  // photodiode's axis the gain is flat, so its unmodelled change moves the bearing most. The
  // window estimator, which models it, is what the evaluation compares this with.
  EXPECT_LT(median, kFollowingMedianRelativeError);
  EXPECT_LT(worst, kFollowingWorstRelativeError);
}

TEST(TwoSampleEstimator, InvalidOptionsThrowNamingTheField) {
  const std::vector<std::pair<const char*, std::function<void(TwoSampleEstimatorOptions&)>>> cases = {
      {"min_rotation_rad", [](auto& o) { o.min_rotation_rad = -1.0; }},
      {"max_pair_dt_s", [](auto& o) { o.max_pair_dt_s = 0.0; }},
      {"min_range_change_m", [](auto& o) { o.min_range_change_m = std::nan(""); }},
      {"max_range_change_rotation_rad", [](auto& o) { o.max_range_change_rotation_rad = -0.1; }},
      {"max_range_change_bearing_rad", [](auto& o) { o.max_range_change_bearing_rad = 0.0; }},
      {"range_change_period_s", [](auto& o) { o.range_change_period_s = INFINITY; }},
  };
  for (const auto& [field, spoil] : cases) {
    TwoSampleEstimatorOptions o;
    spoil(o);
    try {
      TwoSampleEstimator e(o);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace estimator_test
