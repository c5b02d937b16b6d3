#include "v2vlp/localization/noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {
namespace {

constexpr int kDraws = 40000;
// A sample standard deviation over n Gaussian draws has a relative spread of 1/sqrt(2n) = 0.35 %;
// 2 % is more than 5 of those, so a correct model fails this by chance essentially never.
constexpr double kStdRelTol = 0.02;

double sample_std(const std::vector<double>& v) {
  double mean = 0, sq = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  for (double x : v) sq += (x - mean) * (x - mean);
  return std::sqrt(sq / (v.size() - 1));
}

TEST(ShotThermalNoise, FloorMatchesKomineNakagawaByHand) {
  ShotThermalParams p = ShotThermalParams::night();
  p.bandwidth_hz = 10e6;
  const double area = 39.7e-6;
  const ShotThermalNoise noise(p, area);
  const double q = 1.602176634e-19, kt = 1.380649e-23 * 295.0, b = 10e6;
  const double c = 112e-12 / 1e-4 * area;
  const double var_i = 2 * q * 51e-6 * 0.562 * b + 8 * kPi * kt / 10.0 * c * 0.562 * b * b +
                       16 * kPi * kPi * kt * 1.5 / 30e-3 * c * c * 0.0868 * b * b * b;
  EXPECT_NEAR(noise.sigma_w(0.0), std::sqrt(var_i) / 0.54, 1e-12 * std::sqrt(var_i));
}

TEST(ShotThermalNoise, DaylightIsNoisierThanNightAndAveragingDividesBySqrtN) {
  const double area = 39.7e-6;
  const ShotThermalNoise night(ShotThermalParams::night(), area), day(ShotThermalParams::day(), area);
  EXPECT_GT(day.sigma_w(1e-6), 2.0 * night.sigma_w(1e-6));
  ShotThermalParams avg = ShotThermalParams::night();
  avg.averaged_symbols = 12;
  EXPECT_NEAR(ShotThermalNoise(avg, area).sigma_w(1e-6), night.sigma_w(1e-6) / std::sqrt(12.0), 1e-15);
  // Signal shot noise grows with the received power.
  EXPECT_GT(night.sigma_w(1e-3), night.sigma_w(1e-6));
}

TEST(ShotThermalNoise, SamplesHaveTheStatedStandardDeviation) {
  const ShotThermalNoise noise(ShotThermalParams::day(), 1e-4);
  Rng rng(11);
  std::vector<double> v;
  for (int i = 0; i < kDraws; ++i) v.push_back(noise.sample(1e-6, rng));
  EXPECT_NEAR(sample_std(v) / noise.sigma_w(1e-6), 1.0, kStdRelTol);
}

TEST(ShotThermalNoise, InvalidParametersThrow) {
  ShotThermalParams p;
  p.bandwidth_hz = 0.0;
  EXPECT_THROW(ShotThermalNoise(p, 1e-4), std::invalid_argument);
  EXPECT_THROW(ShotThermalNoise(ShotThermalParams{}, -1.0), std::invalid_argument);
  p = ShotThermalParams{};
  p.averaged_symbols = 0;
  EXPECT_THROW(ShotThermalNoise(p, 1e-4), std::invalid_argument);
}

TEST(CompassNoise, BiasIsConstantPerVehicleAndWhiteNoiseHasItsSigma) {
  Rng rng(3);
  const CompassNoise compass(deg_to_rad(0.5), deg_to_rad(0.5), rng);
  std::vector<double> err;
  for (int i = 0; i < kDraws; ++i) err.push_back(angle_diff(0.3, compass.measure(0.3, rng)));
  double mean = 0;
  for (double e : err) mean += e;
  mean /= err.size();
  EXPECT_NEAR(mean, compass.bias_rad(), 5.0 * deg_to_rad(0.5) / std::sqrt(kDraws));
  EXPECT_NEAR(sample_std(err) / deg_to_rad(0.5), 1.0, kStdRelTol);
}

TEST(CompassNoise, MeasurementsWrapAcrossPi) {
  Rng rng(5);
  const CompassNoise compass(0.0, deg_to_rad(2.0), rng);
  for (int i = 0; i < 1000; ++i) {
    const double y = compass.measure(kPi - 1e-3, rng);
    EXPECT_GT(y, -kPi);
    EXPECT_LE(y, kPi);
  }
}

TEST(OdometryNoise, SigmaCombinesSpeedAndDoublyIntegratedAccelerometerNoise) {
  const double q = 150e-6 * 9.80665;
  const OdometryNoise odo(0.02, q);
  const double dt = 0.05;
  EXPECT_NEAR(odo.odometry_sigma_m(dt), std::hypot(0.02 * dt, q * std::sqrt(dt * dt * dt / 3.0)), 1e-18);
  EXPECT_EQ(odo.odometry_sigma_m(0.0), 0.0);
  EXPECT_THROW(OdometryNoise(-1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp
