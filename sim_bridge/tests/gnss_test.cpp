// The GNSS error model against its own definition: a first-order Gauss-Markov process per axis
// with stationary standard deviation sigma and autocorrelation exp(-dt / tau) at lag dt.
#include "v2vlp/sim_bridge/gnss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace v2vlp::sim_bridge {
namespace {

// Every statistical check below allows this many standard errors of its estimator: a correct
// model fails one check with probability ~6e-7 (normal tails). The mistakes that matter are
// far outside: at dt = tau/2, Euler's phi = 1 - dt/tau is ~80 standard errors off in lag 1 and a
// driving noise of sigma instead of sigma sqrt(1 - phi^2) ~150 in sigma; a start at zero fails
// the start-up check outright. (At the beacon step, dt << tau, those variants agree with the
// exact one to first order; that step checks the expm1 form and phi near 1.)
constexpr double kStandardErrors = 5.0;
// Steps of one long series per step length: 2e5 steps x 2 axes keep the run in milliseconds.
constexpr int kSteps = 200000;
// Fresh receivers for the start-up check.
constexpr int kReceivers = 20000;

struct SeriesStats {
  double mean = 0.0, sigma = 0.0, lag1 = 0.0;
  std::size_t n = 0;  // samples pooled over both axes
};

// Mean, standard deviation and lag-1 autocorrelation of one receiver's error series at a
// fixed step, both axes pooled (they are independent and identically distributed).
SeriesStats series_stats(double dt, std::uint64_t seed) {
  Rng rng(seed);
  GaussMarkovGnss g(GnssNoiseParams{}, rng);
  std::vector<double> axis[2];
  for (auto& a : axis) a.reserve(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    const Eigen::Vector2d& e = g.advance(dt, rng);
    axis[0].push_back(e.x());
    axis[1].push_back(e.y());
  }
  SeriesStats s;
  double sum = 0.0, sq = 0.0;
  for (const auto& a : axis)
    for (double v : a) {
      sum += v;
      sq += v * v;
      ++s.n;
    }
  s.mean = sum / static_cast<double>(s.n);
  const double var = sq / static_cast<double>(s.n) - s.mean * s.mean;
  s.sigma = std::sqrt(var);
  double cross = 0.0;
  std::size_t pairs = 0;
  for (const auto& a : axis)
    for (std::size_t k = 1; k < a.size(); ++k) {
      cross += (a[k] - s.mean) * (a[k - 1] - s.mean);
      ++pairs;
    }
  s.lag1 = cross / static_cast<double>(pairs) / var;
  return s;
}

class GaussMarkovGnssAtStep : public ::testing::TestWithParam<double> {};

TEST_P(GaussMarkovGnssAtStep, KeepsTheStationarySigmaAndHasAutocorrelationExpOfMinusDtOverTau) {
  const double dt = GetParam();
  const GnssNoiseParams p;
  const double phi = std::exp(-dt / p.correlation_time_s);
  const SeriesStats s = series_stats(dt, 20240611);
  const double n = static_cast<double>(s.n);
  // Large-sample standard errors of the estimators for an AR(1) series with coefficient phi:
  //  mean:   sigma / sqrt(n) * sqrt((1 + phi) / (1 - phi))
  //  sigma:  sigma / sqrt(2 n) * sqrt((1 + phi^2) / (1 - phi^2))   (delta method on s^2)
  //  lag 1:  sqrt((1 - phi^2) / n)                                 (Bartlett)
  const double se_mean = p.sigma_m / std::sqrt(n) * std::sqrt((1.0 + phi) / (1.0 - phi));
  const double se_sigma = p.sigma_m / std::sqrt(2.0 * n) * std::sqrt((1.0 + phi * phi) / (1.0 - phi * phi));
  const double se_lag1 = std::sqrt((1.0 - phi * phi) / n);
  EXPECT_NEAR(s.mean, 0.0, kStandardErrors * se_mean);
  EXPECT_NEAR(s.sigma, p.sigma_m, kStandardErrors * se_sigma);
  EXPECT_NEAR(s.lag1, phi, kStandardErrors * se_lag1);
}

// The beacon period (phi close to 1, where 1 - phi^2 cancels), half the correlation time,
// and three correlation times (where Euler's 1 - dt/tau would even be negative).
INSTANTIATE_TEST_SUITE_P(BeaconRateHalfTauAndThreeTau, GaussMarkovGnssAtStep, ::testing::Values(0.05, 5.0, 30.0));

TEST(GaussMarkovGnss, StartsFromTheStationaryDistributionWithoutWarmUp) {
  const GnssNoiseParams p;
  double sq = 0.0;
  for (int i = 0; i < kReceivers; ++i) {
    Rng rng(static_cast<std::uint64_t>(i) + 1);
    const GaussMarkovGnss g(p, rng);
    sq += g.error_m().squaredNorm();
  }
  const double n = 2.0 * kReceivers;  // independent receivers, two axes each
  // Standard error of a sample standard deviation from n independent normal draws: sigma / sqrt(2 n).
  EXPECT_NEAR(std::sqrt(sq / n), p.sigma_m, kStandardErrors * p.sigma_m / std::sqrt(2.0 * n));
}

TEST(GaussMarkovGnss, RepeatsWithTheSameSeedAndLeavesTheErrorUnchangedOverAZeroStep) {
  Rng a(7), b(7);
  GaussMarkovGnss ga(GnssNoiseParams{}, a), gb(GnssNoiseParams{}, b);
  const Eigen::Vector2d first = ga.error_m();
  EXPECT_EQ(ga.advance(0.0, a), first);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(ga.advance(0.05, a), gb.advance(0.05, b));
  const Eigen::Vector2d truth(100.0, -50.0);
  EXPECT_EQ(ga.fix(truth, 0.0, a), truth + ga.error_m());
}

TEST(GaussMarkovGnss, WithZeroSigmaIsAPerfectReceiver) {
  Rng rng(3);
  GnssNoiseParams p;
  p.sigma_m = 0.0;
  GaussMarkovGnss g(p, rng);
  EXPECT_EQ(g.fix(Eigen::Vector2d(1.0, 2.0), 0.05, rng), Eigen::Vector2d(1.0, 2.0));
}

void expect_invalid(const GnssNoiseParams& p, const std::string& field) {
  Rng rng(1);
  try {
    GaussMarkovGnss g(p, rng);
    FAIL() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(GaussMarkovGnss, RejectsInvalidParametersNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {-0.1, nan, inf}) {
    GnssNoiseParams p;
    p.sigma_m = bad;
    expect_invalid(p, "sigma_m");
  }
  for (double bad : {0.0, -10.0, nan, inf}) {
    GnssNoiseParams p;
    p.correlation_time_s = bad;
    expect_invalid(p, "correlation_time_s");
  }
}

TEST(GaussMarkovGnss, RejectsANegativeOrNonFiniteStep) {
  Rng rng(1);
  GaussMarkovGnss g(GnssNoiseParams{}, rng);
  for (double bad : {-0.05, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      g.advance(bad, rng);
      FAIL() << "no exception for dt " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("dt_s"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace v2vlp::sim_bridge
