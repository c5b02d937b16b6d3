// Fixed lights (seed 001): trilateration and the nonlinear fit, from the forward model.
#include "v2vlp/localization/fixed_lights.hpp"

#include <gtest/gtest.h>

#include "v2vlp/localization/angles.hpp"
#include "window_sim.hpp"

namespace v2vlp {
namespace {

// Noiseless: the linear system is exact for consistent ranges and LM refines to xtol 1e-10
// relative; 1e-6 m is the project's noiseless promise.
constexpr double kNoiselessFixTolM = 1e-6;

// A garage ceiling: lights every 4 m at 4 m height, each 2 W with a 60 deg semi-angle (m = 1).
// A roof detector at 1.5 m with a 70 deg field of view sees 6.9 m around: 3 lights or more.
std::vector<FixedLight> garage_ceiling() {
  std::vector<FixedLight> lights;
  std::uint32_t id = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) lights.push_back({id++, Eigen::Vector3d(4.0 * i, 4.0 * j, 4.0), Emitter{2.0, 1.0}});
  return lights;
}

Detector roof_detector() {
  Detector d = testing::default_photodiode();
  return d;  // FoV 70 deg, pointing up
}

std::vector<FixedLightReading> readings_at(const FixedLightLocator& loc, const Eigen::Vector2d& p, Rng* rng = nullptr) {
  std::vector<FixedLightReading> out;
  const ShotThermalNoise noise(testing::default_noise_night(), roof_detector().area_m2);
  for (const auto& l : loc.lights()) {
    const auto z = loc.predict(l, p);
    if (!z) continue;
    out.push_back({l.light_id, rng ? noise.sample(*z, *rng) : *z});
  }
  return out;
}

TEST(TrilaterateLinear, IsExactForConsistentRangesAndRefusesCollinearAnchors) {
  const std::vector<Eigen::Vector2d> a = {{0, 0}, {5, 0}, {0, 5}, {5, 5}};
  const Eigen::Vector2d p(1.3, 3.7);
  std::vector<double> r;
  for (const auto& x : a) r.push_back((x - p).norm());
  const auto got = trilaterate_linear(a, r);
  ASSERT_TRUE(got);
  EXPECT_LE((*got - p).norm(), 1e-12);
  EXPECT_FALSE(trilaterate_linear({{0, 0}, {5, 0}, {10, 0}}, {1, 2, 3}));
  EXPECT_FALSE(trilaterate_linear({{0, 0}, {5, 0}}, {1, 2}));
}

TEST(FixedLightLocator, NoiselessReadingsGiveTheTruthOverTheGarage) {
  const FixedLightLocator loc(garage_ceiling(), roof_detector(), 1.5, testing::default_noise_night());
  Rng rng(5);
  std::uniform_real_distribution<double> ux(0.0, 20.0), uy(0.0, 12.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const auto r = loc.locate(readings_at(loc, p));
    ASSERT_EQ(r.status, FixedLightLocator::Status::ok) << r.message << " at " << p.transpose();
    EXPECT_LE((r.position - p).norm(), kNoiselessFixTolM);
    EXPECT_LE((r.linear_start - p).norm(), kNoiselessFixTolM) << "the linear start is exact without noise";
  }
}

TEST(FixedLightLocator, NonlinearFitBeatsTheLinearStartAndMatchesItsCovariance) {
  const FixedLightLocator loc(garage_ceiling(), roof_detector(), 1.5, testing::default_noise_night());
  Rng rng(6);
  // Day-time noise makes the difference visible; at night both are millimetric.
  ShotThermalParams day = testing::default_noise_night();
  day.background_current_a = 740e-6;
  const FixedLightLocator day_loc(garage_ceiling(), roof_detector(), 1.5, day);
  const ShotThermalNoise noise(day, roof_detector().area_m2);
  const Eigen::Vector2d p(7.2, 4.1);
  constexpr int kDraws = 500;
  double se_fit = 0, se_lin = 0, reported = 0;
  for (int i = 0; i < kDraws; ++i) {
    std::vector<FixedLightReading> rd;
    for (const auto& l : day_loc.lights())
      if (auto z = day_loc.predict(l, p)) rd.push_back({l.light_id, noise.sample(*z, rng)});
    const auto r = day_loc.locate(rd);
    ASSERT_EQ(r.status, FixedLightLocator::Status::ok);
    se_fit += (r.position - p).squaredNorm();
    se_lin += (r.linear_start - p).squaredNorm();
    reported += r.covariance.trace();
  }
  std::printf("RMSE fit %.4g m, linear %.4g m, reported sigma %.4g m\n", std::sqrt(se_fit / kDraws),
              std::sqrt(se_lin / kDraws), std::sqrt(reported / kDraws));
  EXPECT_LT(se_fit, se_lin);
  // Mean squared error against the reported variance: 500 draws estimate it to ~6 %; 20 %.
  EXPECT_NEAR(se_fit / reported, 1.0, 0.2);
}

TEST(FixedLightLocator, FewOrCollinearLightsAreDegenerate) {
  // A tunnel: one row of lights along its axis.
  std::vector<FixedLight> tunnel;
  for (std::uint32_t i = 0; i < 6; ++i) tunnel.push_back({i, Eigen::Vector3d(8.0 * i, 0.0, 5.0), Emitter{5.0, 1.0}});
  const FixedLightLocator loc(tunnel, roof_detector(), 1.5, testing::default_noise_night());
  const auto r = loc.locate(readings_at(loc, Eigen::Vector2d(17.0, 1.8)));
  EXPECT_EQ(r.status, FixedLightLocator::Status::degenerate);
  EXPECT_NE(r.message.find("collinear"), std::string::npos);
  EXPECT_EQ(loc.locate({}).status, FixedLightLocator::Status::no_observations);
  EXPECT_EQ(loc.locate({{99, 1e-6}}).status, FixedLightLocator::Status::no_observations);
}

TEST(FixedLightLocator, InvalidMapsThrowAtConstruction) {
  auto lights = garage_ceiling();
  lights[1].light_id = lights[0].light_id;
  EXPECT_THROW(FixedLightLocator(lights, roof_detector(), 1.5, testing::default_noise_night()), std::invalid_argument);
  lights = garage_ceiling();
  lights[0].position.z() = 1.0;  // below the roof
  EXPECT_THROW(FixedLightLocator(lights, roof_detector(), 1.5, testing::default_noise_night()), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp
