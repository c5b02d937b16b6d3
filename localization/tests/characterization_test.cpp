// Characterization fits (seed 000 §7.1) checked against the forward model: readings are
// generated with Channel for a known m and A*g (LED and photodiode placed in the world and
// turned by the commanded angles), then the fits must give back m and A*g.
#include "v2vlp/localization/characterization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp {
namespace {

// Noiseless readings fit exactly: Gauss-Newton on a zero-residual problem converges
// quadratically, so m comes back to rounding. The readings pass through cos, pow and 1/d^2
// (a few ulps each) and the fit divides by the spread of ln cos(phi); 1e-10 relative leaves
// that conditioning four orders of magnitude of room while catching any model mismatch (a
// wrong exponent, a forgotten N or P_t shows up at 1e-3 or worse).
constexpr double kNoiselessRelTol = 1e-10;

// The Lambertian orders of the project's solver tests, plus non-integer ones.
const std::vector<double> kCharacterizedOrders = {1.0, 1.5, 2.0, 3.0, 4.7, 11.0};

struct Link {
  double power_w = 1.0;
  double order = 1.0;
  double area_m2 = 1e-4;
  double gain = 1.0;
  double noise_w = 0.0;
  double fov_rad = kPi / 2.0;
};

Channel make_channel(const Link& l) {
  Emitter e;
  e.power_w = l.power_w;
  e.lambertian_order = l.order;
  Detector d;
  d.area_m2 = l.area_m2;
  d.gain = l.gain;
  d.noise_w = l.noise_w;
  d.fov_rad = l.fov_rad;
  return Channel(e, d);
}

// The forward model in world coordinates: the photodiode at the origin facing east and turned
// by `incidence`; the LED `distance` east, facing the photodiode and turned by `irradiance`.
double reading(const Channel& ch, double distance, double irradiance, double incidence) {
  const auto p = ch.received_power(Eigen::Vector2d(distance, 0.0), kPi + irradiance, Eigen::Vector2d::Zero(), incidence);
  EXPECT_TRUE(p.has_value()) << "test geometry outside the light cone";
  return p.value_or(0.0);
}

// An angular sweep: the LED turned through `angles_deg` at one distance, photodiode aligned.
std::vector<OrderSample> sweep(const Channel& ch, const std::string& series, double distance,
                               const std::vector<double>& angles_deg, double incidence_rad = 0.0) {
  std::vector<OrderSample> out;
  for (double a : angles_deg) {
    OrderSample s;
    s.series = series;
    s.irradiance_rad = deg_to_rad(a);
    s.incidence_rad = incidence_rad;
    s.rss_w = reading(ch, distance, s.irradiance_rad, incidence_rad);
    s.noise_w = ch.noise_w();
    out.push_back(s);
  }
  return out;
}

const std::vector<double> kSweepDeg = {0, 10, -15, 20, 30, -35, 40, 50, 60, -70};

TEST(LambertianOrderFit, RecoversEveryOrderFromNoiselessSweepsAtSeveralDistances) {
  for (double m : kCharacterizedOrders) {
    Link l;
    l.order = m;
    l.noise_w = 3e-7;  // a non-zero offset, so that (P - N) is exercised
    const Channel ch = make_channel(l);
    auto samples = sweep(ch, "near", 0.4, kSweepDeg);
    const auto far = sweep(ch, "far", 1.3, kSweepDeg);
    samples.insert(samples.end(), far.begin(), far.end());
    const FitResult r = fit_lambertian_order(samples);
    ASSERT_EQ(r.status, FitStatus::ok) << "m=" << m << ": " << r.message;
    EXPECT_NEAR(r.estimate, m, kNoiselessRelTol * m) << "m=" << m;
    EXPECT_EQ(r.samples, samples.size());
    EXPECT_EQ(r.groups, 2u);
    EXPECT_LT(r.rms_relative_residual, kNoiselessRelTol);
    for (std::size_t i = 0; i < samples.size(); ++i)
      EXPECT_NEAR(r.fitted_w[i], samples[i].rss_w, kNoiselessRelTol * samples[i].rss_w) << "sample " << i;
  }
}

TEST(LambertianOrderFit, RecoversRandomRealOrdersWithSeriesOfDifferentPowersAndATiltedPhotodiode) {
  Rng rng(20240601);
  std::uniform_real_distribution<double> order(0.3, 30.0), dist(0.2, 3.0), power(0.05, 5.0), tilt(-1.2, 1.2);
  for (int trial = 0; trial < 500; ++trial) {
    const double m = order(rng);
    std::vector<OrderSample> samples;
    for (int s = 0; s < 3; ++s) {
      Link l;
      l.order = m;
      l.power_w = power(rng);
      l.noise_w = 1e-9 * s;
      const double incidence = tilt(rng);  // known, constant within the series
      const auto part = sweep(make_channel(l), "s" + std::to_string(s), dist(rng), {0, 12, 25, -38, 52}, incidence);
      samples.insert(samples.end(), part.begin(), part.end());
    }
    const FitResult r = fit_lambertian_order(samples);
    ASSERT_EQ(r.status, FitStatus::ok) << "trial " << trial << " m=" << m << ": " << r.message;
    ASSERT_NEAR(r.estimate, m, kNoiselessRelTol * m) << "trial " << trial;
  }
}

TEST(LambertianOrderFit, TwoReadingsAtDifferentAnglesGiveTheSeedsEq22) {
  Link l;
  l.order = 4.7;
  const Channel ch = make_channel(l);
  const auto samples = sweep(ch, "", 1.0, {10, 45});
  const FitResult r = fit_lambertian_order(samples);
  ASSERT_EQ(r.status, FitStatus::ok) << r.message;
  const double eq22 = std::log(samples[0].rss_w / samples[1].rss_w) /
                      std::log(std::cos(samples[0].irradiance_rad) / std::cos(samples[1].irradiance_rad));
  EXPECT_NEAR(r.estimate, eq22, kNoiselessRelTol * eq22);
  EXPECT_NEAR(r.estimate, 4.7, kNoiselessRelTol * 4.7);
  EXPECT_TRUE(std::isnan(r.std_error)) << "two samples, two parameters: no spare degree of freedom";
}

// With AWGN the fit is unbiased and its reported standard error matches the actual scatter.
TEST(LambertianOrderFit, StandardErrorMatchesTheScatterOfNoisyFits) {
  constexpr int kTrials = 400;
  // The share of |error| < 2 sigma is 95.4% for a Gaussian estimate. Over 400 trials its
  // binomial standard deviation is 1.0%; [0.91, 0.99] is four of those on each side, so a
  // correct standard error passes and one off by a factor of 1.5 either way fails.
  constexpr double kMinShareWithin2Sigma = 0.91, kMaxShareWithin2Sigma = 0.99;
  // The mean of 400 z-scores has standard deviation 0.05; 0.25 is five of those: a bias
  // of a quarter standard error fails.
  constexpr double kMaxMeanZ = 0.25;
  Rng rng(7);
  Link l;
  l.order = 2.7;
  l.noise_w = 1e-6;
  const Channel ch = make_channel(l);
  const auto clean = sweep(ch, "a", 0.5, {0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60});
  const double sigma = 0.01 * clean.front().rss_w;  // 40 dB SNR at the aligned reading
  const AwgnNoise noise(sigma);
  int within = 0;
  double sum_z = 0.0, sum_rms = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    auto noisy = clean;
    for (auto& s : noisy) s.rss_w = noise.sample(s.rss_w, rng);
    const FitResult r = fit_lambertian_order(noisy);
    ASSERT_EQ(r.status, FitStatus::ok) << r.message;
    ASSERT_TRUE(r.std_error > 0.0);
    const double z = (r.estimate - l.order) / r.std_error;
    within += std::abs(z) < 2.0;
    sum_z += z;
    sum_rms += r.rms_residual_w;
  }
  const double share = static_cast<double>(within) / kTrials;
  EXPECT_GE(share, kMinShareWithin2Sigma);
  EXPECT_LE(share, kMaxShareWithin2Sigma);
  EXPECT_LT(std::abs(sum_z / kTrials), kMaxMeanZ);
  // The RMS residual estimates sigma * sqrt((n - p) / n) (13 samples, 2 parameters): within 10%
  // on average over 400 fits (its own scatter is ~20% per fit, 1% on the mean).
  constexpr double kRmsRelTol = 0.10;
  EXPECT_NEAR(sum_rms / kTrials, sigma * std::sqrt(11.0 / 13.0), kRmsRelTol * sigma);
}

TEST(LambertianOrderFit, KeepsReadingsBelowTheNoiseOffsetInTheRefinement) {
  // At 85 deg an order-11 LED gives almost nothing: with noise some readings fall below N.
  // The log-linear start must skip them and the fit in watts must still use them.
  Rng rng(99);
  Link l;
  l.order = 11.0;
  l.noise_w = 2e-6;
  const Channel ch = make_channel(l);
  auto samples = sweep(ch, "", 0.5, {0, 10, 20, 30, 40, 80, 84, 85, 86, 87});
  const AwgnNoise noise(1e-4 * (samples.front().rss_w - l.noise_w));
  int below = 0;
  for (auto& s : samples) {
    s.rss_w = noise.sample(s.rss_w, rng);
    below += s.rss_w <= s.noise_w;
  }
  ASSERT_GT(below, 0) << "the draw should put a reading below N";
  const FitResult r = fit_lambertian_order(samples);
  ASSERT_EQ(r.status, FitStatus::ok) << r.message;
  EXPECT_EQ(r.samples, samples.size());
  // 40 dB above the noise at the aligned reading and ten samples: m to well within 5 standard errors.
  EXPECT_NEAR(r.estimate, l.order, 5.0 * r.std_error);
}

TEST(LambertianOrderFit, LeavesOutSeriesWithASingleAngleAndSaysSo) {
  Link l;
  l.order = 1.5;
  const Channel ch = make_channel(l);
  auto samples = sweep(ch, "sweep", 0.8, {0, 20, 40, 60});
  const auto repeat = sweep(ch, "repeat", 0.3, {25, 25, -25});
  samples.insert(samples.end(), repeat.begin(), repeat.end());
  const FitResult r = fit_lambertian_order(samples);
  ASSERT_EQ(r.status, FitStatus::ok) << r.message;
  EXPECT_NEAR(r.estimate, 1.5, kNoiselessRelTol * 1.5);
  EXPECT_EQ(r.samples, 4u);
  EXPECT_EQ(r.groups, 1u);
  EXPECT_NE(r.message.find("1 series"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isnan(r.fitted_w[4]));
}

TEST(LambertianOrderFit, ReportsNotEnoughSamplesForFewerThanTwo) {
  const Channel ch = make_channel(Link{});
  EXPECT_EQ(fit_lambertian_order({}).status, FitStatus::not_enough_samples);
  EXPECT_EQ(fit_lambertian_order(sweep(ch, "", 1.0, {30})).status, FitStatus::not_enough_samples);
}

TEST(LambertianOrderFit, ReportsDegenerateGeometryWhenEverySeriesHasOneAngle) {
  const Channel ch = make_channel(Link{});
  EXPECT_EQ(fit_lambertian_order(sweep(ch, "", 1.0, {30, 30, 30})).status, FitStatus::degenerate_geometry);
  // +phi and -phi have the same cosine: no information on m.
  EXPECT_EQ(fit_lambertian_order(sweep(ch, "", 1.0, {-40, 40})).status, FitStatus::degenerate_geometry);
  // Two series, each at one angle: the series scales absorb everything.
  auto two = sweep(ch, "a", 1.0, {10, 10});
  const auto b = sweep(ch, "b", 2.0, {50});
  two.insert(two.end(), b.begin(), b.end());
  EXPECT_EQ(fit_lambertian_order(two).status, FitStatus::degenerate_geometry);
}

TEST(LambertianOrderFit, ReportsNotEnoughSamplesWhenAllButOneReadingIsAtOrBelowTheOffset) {
  Link l;
  l.noise_w = 1e-3;
  auto samples = sweep(make_channel(l), "", 1.0, {0, 30, 60});
  samples[1].rss_w = samples[2].rss_w = l.noise_w;  // dark
  EXPECT_EQ(fit_lambertian_order(samples).status, FitStatus::not_enough_samples);
}

TEST(LambertianOrderFit, ReportsNonphysicalWhenReadingsRiseOffAxis) {
  auto samples = sweep(make_channel(Link{}), "", 1.0, {0, 30, 60});
  std::swap(samples[0].rss_w, samples[2].rss_w);
  const FitResult r = fit_lambertian_order(samples);
  EXPECT_EQ(r.status, FitStatus::nonphysical);
  EXPECT_LT(r.estimate, 0.0);
}

TEST(LambertianOrderFit, ReportsInvalidSamplesNamingIndexAndField) {
  const auto good = sweep(make_channel(Link{}), "", 1.0, {0, 30, 60});
  struct Case {
    const char* field;
    void (*spoil)(OrderSample&);
  };
  const Case cases[] = {
      {"rss_w", [](OrderSample& s) { s.rss_w = std::nan(""); }},
      {"rss_w", [](OrderSample& s) { s.rss_w = INFINITY; }},
      {"noise_w", [](OrderSample& s) { s.noise_w = -INFINITY; }},
      {"irradiance_rad", [](OrderSample& s) { s.irradiance_rad = kPi / 2.0; }},
      {"irradiance_rad", [](OrderSample& s) { s.irradiance_rad = std::nan(""); }},
      {"incidence_rad", [](OrderSample& s) { s.incidence_rad = -2.0; }},
  };
  for (const auto& c : cases) {
    auto samples = good;
    c.spoil(samples[2]);
    const FitResult r = fit_lambertian_order(samples);
    EXPECT_EQ(r.status, FitStatus::invalid) << c.field;
    EXPECT_NE(r.message.find("sample 2"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(c.field), std::string::npos) << r.message;
  }
}

// A*g ------------------------------------------------------------------------------------

std::vector<GainSample> gain_samples(const Link& l, const std::vector<double>& distances, double irradiance = 0.0,
                                     double incidence = 0.0) {
  const Channel ch = make_channel(l);
  std::vector<GainSample> out;
  for (double d : distances) {
    GainSample s;
    s.distance_m = d;
    s.irradiance_rad = irradiance;
    s.incidence_rad = incidence;
    s.tx_power_w = l.power_w;
    s.noise_w = l.noise_w;
    s.rss_w = reading(ch, d, irradiance, incidence);
    out.push_back(s);
  }
  return out;
}

TEST(AreaGainFit, RecoversAreaTimesGainFromAlignedNoiselessReadings) {
  for (double m : kCharacterizedOrders) {
    Link l;
    l.order = m;
    l.power_w = 2.5;                                        // P_t != 1: the seed's printed Eq. 23 drops it
    l.noise_w = 4e-7;                                       // N != 0: and N
    l.area_m2 = 39.7e-6;
    l.gain = Detector::concentrator_gain(1.5, deg_to_rad(70.0));  // the project's default photodiode
    const auto samples = gain_samples(l, {0.2, 0.35, 0.5, 0.8, 1.0, 1.5, 2.0});
    const FitResult r = fit_area_gain(samples, m);
    ASSERT_EQ(r.status, FitStatus::ok) << r.message;
    const double truth = l.area_m2 * l.gain;
    EXPECT_NEAR(r.estimate, truth, kNoiselessRelTol * truth) << "m=" << m;
    EXPECT_LT(r.rms_relative_residual, kNoiselessRelTol);
    EXPECT_EQ(r.samples, samples.size());
  }
}

TEST(AreaGainFit, RecoversAreaTimesGainFromReadingsAtKnownOffAxisAnglesAndMixedPowers) {
  Rng rng(5);
  std::uniform_real_distribution<double> order(0.3, 30.0), dist(0.1, 5.0), power(0.01, 10.0), angle(-1.4, 1.4),
      area(1e-6, 1e-3), gain(0.5, 10.0);
  for (int trial = 0; trial < 500; ++trial) {
    Link l;
    l.order = order(rng);
    l.area_m2 = area(rng);
    l.gain = gain(rng);
    std::vector<GainSample> samples;
    for (int k = 0; k < 6; ++k) {
      l.power_w = power(rng);
      const auto s = gain_samples(l, {dist(rng)}, angle(rng), angle(rng));
      samples.insert(samples.end(), s.begin(), s.end());
    }
    const FitResult r = fit_area_gain(samples, l.order);
    ASSERT_EQ(r.status, FitStatus::ok) << r.message;
    const double truth = l.area_m2 * l.gain;
    ASSERT_NEAR(r.estimate, truth, kNoiselessRelTol * truth) << "trial " << trial;
  }
}

TEST(AreaGainFit, StandardErrorMatchesTheScatterOfNoisyFits) {
  constexpr int kTrials = 400;
  // Same reasoning as for the order fit: 95.4% expected, binomial sd 1.0% over 400 trials.
  constexpr double kMinShareWithin2Sigma = 0.91, kMaxShareWithin2Sigma = 0.99;
  constexpr double kMaxMeanZ = 0.25;
  Rng rng(11);
  Link l;
  l.order = 1.0;
  l.area_m2 = 1e-4;
  l.gain = 3.0;
  const auto clean = gain_samples(l, {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0});
  const AwgnNoise noise(0.02 * clean.back().rss_w);
  int within = 0;
  double sum_z = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    auto noisy = clean;
    for (auto& s : noisy) s.rss_w = noise.sample(s.rss_w, rng);
    const FitResult r = fit_area_gain(noisy, l.order);
    ASSERT_EQ(r.status, FitStatus::ok) << r.message;
    const double z = (r.estimate - l.area_m2 * l.gain) / r.std_error;
    within += std::abs(z) < 2.0;
    sum_z += z;
  }
  const double share = static_cast<double>(within) / kTrials;
  EXPECT_GE(share, kMinShareWithin2Sigma);
  EXPECT_LE(share, kMaxShareWithin2Sigma);
  EXPECT_LT(std::abs(sum_z / kTrials), kMaxMeanZ);
}

TEST(AreaGainFit, ChainedWithTheOrderFitRecoversBothFromNoiselessReadings) {
  Link l;
  l.order = Emitter::lambertian_order_from_half_angle(deg_to_rad(30.0));  // the project's tail light
  l.area_m2 = 39.7e-6;
  l.gain = 2.0;
  l.noise_w = 1e-8;
  const FitResult m = fit_lambertian_order(sweep(make_channel(l), "", 1.0, kSweepDeg));
  ASSERT_EQ(m.status, FitStatus::ok) << m.message;
  const FitResult ag = fit_area_gain(gain_samples(l, {0.5, 1.0, 2.0}), m.estimate);
  ASSERT_EQ(ag.status, FitStatus::ok) << ag.message;
  EXPECT_NEAR(m.estimate, l.order, kNoiselessRelTol * l.order);
  EXPECT_NEAR(ag.estimate, l.area_m2 * l.gain, kNoiselessRelTol * l.area_m2 * l.gain);
}

TEST(AreaGainFit, ReportsStatusesInsteadOfThrowing) {
  const Link l;
  const auto good = gain_samples(l, {0.5, 1.0});
  EXPECT_EQ(fit_area_gain({}, 1.0).status, FitStatus::not_enough_samples);
  EXPECT_EQ(fit_area_gain(good, 0.0).status, FitStatus::invalid);
  EXPECT_EQ(fit_area_gain(good, std::nan("")).status, FitStatus::invalid);
  auto dark = good;
  for (auto& s : dark) s.rss_w = s.noise_w - 1e-9;
  EXPECT_EQ(fit_area_gain(dark, 1.0).status, FitStatus::nonphysical);
  // A single reading is Eq. 23 itself: an estimate, but no spare sample for a standard error.
  const FitResult one = fit_area_gain({good[0]}, 1.0);
  EXPECT_EQ(one.status, FitStatus::ok);
  EXPECT_TRUE(std::isnan(one.std_error));
}

TEST(AreaGainFit, ReportsInvalidSamplesNamingIndexAndField) {
  const auto good = gain_samples(Link{}, {0.5, 1.0});
  struct Case {
    const char* field;
    void (*spoil)(GainSample&);
  };
  const Case cases[] = {
      {"distance_m", [](GainSample& s) { s.distance_m = 0.0; }},
      {"distance_m", [](GainSample& s) { s.distance_m = INFINITY; }},
      {"tx_power_w", [](GainSample& s) { s.tx_power_w = -1.0; }},
      {"rss_w", [](GainSample& s) { s.rss_w = std::nan(""); }},
      {"irradiance_rad", [](GainSample& s) { s.irradiance_rad = 1.6; }},
      {"incidence_rad", [](GainSample& s) { s.incidence_rad = -kPi / 2.0; }},
      {"noise_w", [](GainSample& s) { s.noise_w = std::nan(""); }},
  };
  for (const auto& c : cases) {
    auto samples = good;
    c.spoil(samples[1]);
    const FitResult r = fit_area_gain(samples, 1.0);
    EXPECT_EQ(r.status, FitStatus::invalid) << c.field;
    EXPECT_NE(r.message.find("sample 1"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(c.field), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace v2vlp
