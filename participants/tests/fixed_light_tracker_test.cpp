// FixedLightTracker: a vehicle's own position from the lights overhead, against the forward
// model (fixed_light_power) at known positions; and its handling of bad and awkward input.
#include "v2vlp/participants/fixed_light_tracker.hpp"

#include "fixed_lights_scene.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <random>

namespace fixed_light_tracker_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;

using namespace v2vlp::test;

// Noiseless readings: the locator's LM stops at relative tolerances of 1e-10 on positions of
// metres; 1e-6 m leaves a wide margin.
constexpr double kNoiselessToleranceM = 1e-6;

TEST(FixedLightTracker, LocatesEachInstantAtTheTruthWhenTheNextBegins) {
  const auto lights = grid_of_lights();
  FixedLightTracker tracker(ego_with_roof(), lights);
  std::mt19937_64 rng(3);
  // Inside the grid (its cells and their edges: the roof sees at least four lights there).
  std::uniform_real_distribution<double> u(0.0, 12.0);
  std::vector<Eigen::Vector2d> truth;
  int fixes = 0;
  for (int k = 0; k < 2000; ++k) {
    truth.emplace_back(u(rng), u(rng));
    for (const auto& s : readings_at(truth.back(), 0.01 * k, lights)) {
      const auto fix = tracker.add(s);
      if (!fix) continue;
      ++fixes;
      const auto i = static_cast<std::size_t>(std::lround(fix->time_s / 0.01));
      ASSERT_LT(i, truth.size());
      EXPECT_LT((fix->position - truth[i]).norm(), kNoiselessToleranceM) << "instant " << i;
      EXPECT_EQ(fix->station_id, kEgo);
      EXPECT_EQ(fix->method, "fixed_lights");
      EXPECT_GE(fix->lights_used, 3);
    }
  }
  const auto last = tracker.flush();
  ASSERT_TRUE(last.has_value());
  EXPECT_LT((last->position - truth.back()).norm(), kNoiselessToleranceM);
  EXPECT_EQ(fixes + 1, 2000);
  EXPECT_EQ(tracker.stats().fixes, 2000u);
  EXPECT_FALSE(tracker.flush().has_value()) << "nothing open after a flush";
}

TEST(FixedLightTracker, ACovarianceThatMatchesTheSpreadOfNoisyFixes) {
  const auto lights = grid_of_lights();
  FixedLightTrackerOptions o;
  FixedLightTracker tracker(ego_with_roof(), lights, o);
  const ShotThermalNoise noise(o.receiver_noise, ego_with_roof().roof->detector.area_m2);
  Rng rng(11);
  const Eigen::Vector2d at(5.0, 6.5);
  double chi2 = 0.0;
  int n = 0;
  for (int k = 0; k <= 4000; ++k) {
    for (auto s : readings_at(at, 0.01 * k, lights)) {
      s.rss_w = noise.sample(s.rss_w, rng);
      if (auto fix = tracker.add(s)) {
        const Eigen::Vector2d e = fix->position - at;
        chi2 += e.dot(fix->covariance.inverse() * e);
        ++n;
      }
    }
  }
  ASSERT_EQ(n, 4000);
  // e^T C^-1 e is chi-square(2), mean 2, standard deviation of the mean 2/sqrt(4000) = 0.032:
  // [1.85, 2.15] is about five of them.
  EXPECT_NEAR(chi2 / n, 2.0, 0.15);
}

TEST(FixedLightTracker, FewerThanThreeLightsOrACollinearRowGiveNoFixAndAreCounted) {
  auto lights = grid_of_lights();
  FixedLightTracker tracker(ego_with_roof(), lights);
  auto rs = readings_at({5.0, 5.0}, 0.0, lights);
  ASSERT_GE(rs.size(), 4u);
  tracker.add(rs[0]);
  tracker.add(rs[1]);
  EXPECT_FALSE(tracker.flush().has_value());
  EXPECT_EQ(tracker.stats().degenerate, 1u);
  // One row of lights (x = 4 m, y = 0, 4, 8, 12): the mirror image across it fits as well.
  for (const auto& s : readings_at({5.0, 5.0}, 1.0, lights))
    if (std::abs(lights[s.tx_station_id - kFirstInfrastructureStationId].position.x() - 4.0) < 1e-9) tracker.add(s);
  EXPECT_FALSE(tracker.flush().has_value());
  EXPECT_EQ(tracker.stats().degenerate, 2u);
}

TEST(FixedLightTracker, BadLateAndDuplicateReadingsAreCountedAndTheGoodOnesStillLocate) {
  const auto lights = grid_of_lights();
  FixedLightTracker tracker(ego_with_roof(), lights);
  const Eigen::Vector2d at(6.0, 2.0);
  auto rs = readings_at(at, 1.0, lights);
  PhotodiodeData nan = rs[0];
  nan.rss_w = std::numeric_limits<double>::quiet_NaN();
  PhotodiodeData inf_time = rs[0];
  inf_time.time_s = std::numeric_limits<double>::infinity();
  PhotodiodeData other_detector = rs[0];
  other_detector.detector_id = 0;
  for (const auto& s : {nan, inf_time, other_detector}) EXPECT_FALSE(tracker.add(s).has_value());
  for (const auto& s : rs) tracker.add(s);
  tracker.add(rs[1]);  // again, same instant
  PhotodiodeData late = rs[2];
  late.time_s = 0.5;
  EXPECT_FALSE(tracker.add(late).has_value());
  const auto fix = tracker.add(readings_at(at, 1.01, lights).front());  // the next instant closes 1.0
  ASSERT_TRUE(fix.has_value());
  EXPECT_DOUBLE_EQ(fix->time_s, 1.0);
  EXPECT_LT((fix->position - at).norm(), kNoiselessToleranceM);
  const auto& st = tracker.stats();
  EXPECT_EQ(st.invalid, 2u);
  EXPECT_EQ(st.wrong_detector, 1u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.late, 1u);
}

TEST(FixedLightTracker, AVehicleWithoutARoofDetectorOrABadMapThrowsAtConstruction) {
  VehicleConfig no_roof;
  no_roof.station_id = 3;
  EXPECT_THROW(FixedLightTracker(no_roof, grid_of_lights()), std::invalid_argument);
  auto lights = grid_of_lights();
  lights[3].light_id = lights[2].light_id;
  EXPECT_THROW(FixedLightTracker(ego_with_roof(), lights), std::invalid_argument);
  FixedLightTrackerOptions o;
  o.max_position_sigma_m = 0.0;
  EXPECT_THROW(FixedLightTracker(ego_with_roof(), grid_of_lights(), o), std::invalid_argument);
}

}  // namespace
}  // namespace fixed_light_tracker_test
