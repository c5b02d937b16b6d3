#include "study_sim.hpp"

#include <algorithm>
#include <chrono>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp::study {

namespace {

// Study link (see study_channel): 1 W LED, 1 cm^2 photodiode, unit gain, the seed's 90 deg FoV.
constexpr double kLedPowerW = 1.0;
constexpr double kDetectorAreaM2 = 1e-4;
constexpr double kDetectorGain = 1.0;
constexpr double kFovRad = kPi / 2.0;
// Known residual offset N: about 1/300 of the weakest reading within coverage (K/100 ~ 3e-7 W at
// m = 1), so that subtracting it matters but the threshold is set by the signal.
constexpr double kNoiseOffsetW = 1e-9;

// Drawn distances start here: twice the solvers' default minimum range (1 cm, seed §5.2), so the
// truth is never at the filter's edge. Angles whose coverage ends below this are drawn again; that
// trims only links with cos^m(phi) cos(theta) < 4e-6, i.e. within a hair of +-90 deg.
constexpr double kMinDistanceM = 0.02;
// Range-change trials need |d2 - d1| of at least 1 cm: d2 = eps / (1 - sqrt(...)) is 0/0 as
// eps -> 0, and an accelerometer does not resolve less over one beacon interval anyway.
constexpr double kMinRangeChangeM = 0.01;
// A geometry that cannot be drawn in this many attempts means a broken configuration, not bad luck
// (the rejection rate is far below 1%).
constexpr int kMaxDrawAttempts = 1000;
// Progress is reported every this many trials.
constexpr int kProgressEvery = 250;
// Root bracketing for the coverage and angle-freedom thresholds: full double precision.
constexpr int kRootBits = 52;
constexpr std::uintmax_t kRootMaxIterations = 200;

double solve_decreasing(const std::function<double(double)>& f, double lo, double hi) {
  std::uintmax_t iterations = kRootMaxIterations;
  const auto [a, b] = boost::math::tools::toms748_solve(f, lo, hi, boost::math::tools::eps_tolerance<double>(kRootBits),
                                                         iterations);
  return 0.5 * (a + b);
}

LinkAngles angles_of(double irradiance, double incidence) {
  LinkAngles a;
  a.irradiance = irradiance;
  a.incidence = incidence;
  return a;
}

struct Geometry {
  double bearing = 0.0;
  double d1 = 0.0, d2 = 0.0;
  double led_yaw1 = 0.0, pd_yaw1 = 0.0, led_yaw2 = 0.0, pd_yaw2 = 0.0;
  double rss1 = 0.0, rss2 = 0.0;
};

enum class Motion { rx, tx, both, range };

Motion motion_of(Scenario s) {
  switch (s) {
    case Scenario::rx_rotation:
    case Scenario::rx_rotation_noisy: return Motion::rx;
    case Scenario::tx_rotation:
    case Scenario::tx_rotation_noisy: return Motion::tx;
    case Scenario::both_rotation:
    case Scenario::both_rotation_noisy: return Motion::both;
    case Scenario::range_change: return Motion::range;
  }
  return Motion::rx;
}

bool noisy(Scenario s) {
  return s == Scenario::rx_rotation_noisy || s == Scenario::tx_rotation_noisy || s == Scenario::both_rotation_noisy;
}

// Seed §5: phi1, phi2, theta1, theta2 uniform over their admissible ranges (the ones that do not
// change in a scenario are drawn once); the bearing uniform over the circle; the distance uniform
// between kMinDistanceM and the coverage of both samples (P >= P_min at both).
class GeometrySampler {
 public:
  GeometrySampler(const Channel& channel, const Coverage& cov, double rotation_threshold_rad)
      : channel_(channel), cov_(cov), threshold_(rotation_threshold_rad),
        phi_(-kPi / 2.0, kPi / 2.0), theta_(-channel.fov_rad(), channel.fov_rad()), bearing_(-kPi, kPi) {}

  Geometry draw(Motion motion, Rng& rng) {
    for (int attempt = 0; attempt < kMaxDrawAttempts; ++attempt) {
      const double b = bearing_(rng);
      const double phi1 = phi_(rng), theta1 = theta_(rng);
      const double phi2 = (motion == Motion::tx || motion == Motion::both) ? phi_(rng) : phi1;
      const double theta2 = (motion == Motion::rx || motion == Motion::both) ? theta_(rng) : theta1;
      Geometry g;
      g.bearing = b;
      g.led_yaw1 = wrap_pi(b + kPi - phi1);
      g.led_yaw2 = wrap_pi(b + kPi - phi2);
      g.pd_yaw1 = wrap_pi(b - theta1);
      g.pd_yaw2 = wrap_pi(b - theta2);
      const double led_turn = std::abs(angle_diff(g.led_yaw1, g.led_yaw2));
      const double pd_turn = std::abs(angle_diff(g.pd_yaw1, g.pd_yaw2));
      // A turn below the dispatcher's threshold counts as "no rotation" (two_sample.hpp).
      if ((motion == Motion::tx || motion == Motion::both) && led_turn < threshold_) continue;
      if ((motion == Motion::rx || motion == Motion::both) && pd_turn < threshold_) continue;

      const LinkAngles a1 = link_angles(b, g.led_yaw1, g.pd_yaw1);
      const LinkAngles a2 = link_angles(b, g.led_yaw2, g.pd_yaw2);
      const double signal_min = cov_.threshold_w - channel_.noise_w();
      const double reach1 = std::sqrt(channel_.k() * channel_.angular_gain(a1.irradiance, a1.incidence) / signal_min);
      const double reach2 = std::sqrt(channel_.k() * channel_.angular_gain(a2.irradiance, a2.incidence) / signal_min);
      const double reach = std::min(reach1, reach2);
      if (!(reach > kMinDistanceM)) continue;
      std::uniform_real_distribution<double> dist(kMinDistanceM, reach);
      g.d1 = dist(rng);
      g.d2 = motion == Motion::range ? dist(rng) : g.d1;
      if (motion == Motion::range && std::abs(g.d2 - g.d1) < kMinRangeChangeM) continue;

      const std::optional<double> p1 = channel_.received_power(g.d1, a1);
      const std::optional<double> p2 = channel_.received_power(g.d2, a2);
      if (!p1 || !p2) continue;  // an angle rounded onto the edge of the admissible range
      g.rss1 = *p1;
      g.rss2 = *p2;
      return g;
    }
    throw std::runtime_error("study: could not draw an admissible geometry in " + std::to_string(kMaxDrawAttempts) +
                             " attempts (m = " + std::to_string(channel_.lambertian_order()) + ")");
  }

 private:
  const Channel& channel_;
  Coverage cov_;
  double threshold_;
  std::uniform_real_distribution<double> phi_, theta_, bearing_;
};

TwoSampleSolution solve(const TwoSampleSolver& solver, Motion motion, const TwoSampleMeasurement& m) {
  switch (motion) {
    case Motion::rx: return solver.solve_rx_rotation(m);
    case Motion::tx: return solver.solve_tx_rotation(m);
    case Motion::both: return solver.solve_both_rotation(m);
    case Motion::range: return solver.solve_range_change(m);
  }
  return solver.solve(m);
}

Rng make_rng(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  return Rng(seq);
}

}  // namespace

const char* to_string(Scenario s) {
  switch (s) {
    case Scenario::rx_rotation: return "rx_rotation";
    case Scenario::tx_rotation: return "tx_rotation";
    case Scenario::both_rotation: return "both_rotation";
    case Scenario::rx_rotation_noisy: return "rx_rotation_compass_noise";
    case Scenario::tx_rotation_noisy: return "tx_rotation_compass_noise";
    case Scenario::both_rotation_noisy: return "both_rotation_compass_noise";
    case Scenario::range_change: return "range_change";
  }
  return "?";
}

Channel study_channel(double lambertian_order) {
  Emitter e;
  e.power_w = kLedPowerW;
  e.lambertian_order = lambertian_order;
  Detector d;
  d.area_m2 = kDetectorAreaM2;
  d.gain = kDetectorGain;
  d.fov_rad = kFovRad;
  d.noise_w = kNoiseOffsetW;
  return Channel(e, d);
}

Coverage coverage(const Channel& channel, double max_path_loss_db) {
  if (!(std::isfinite(max_path_loss_db) && max_path_loss_db > 0.0))
    throw std::invalid_argument("max_path_loss_db must be finite and > 0");
  const LinkAngles aligned = angles_of(0.0, 0.0);
  const double reference = *channel.received_power(1.0, aligned);
  Coverage c;
  c.max_path_loss_db = max_path_loss_db;
  c.threshold_w = channel.noise_w() + std::pow(10.0, -max_path_loss_db / 10.0) * (reference - channel.noise_w());
  // P(d) decreases with d: bracket from 1 mm to beyond any reach, in log d so TOMS 748 sees a smooth function.
  const auto f = [&](double log_d) { return *channel.received_power(std::exp(log_d), aligned) - c.threshold_w; };
  c.distance_m = std::exp(solve_decreasing(f, std::log(1e-3), std::log(1e9)));
  return c;
}

AngleFreedom angle_freedom(const Channel& channel, const Coverage& cov) {
  AngleFreedom a;
  a.lambertian_order = channel.lambertian_order();
  a.distance_m = cov.distance_m / 2.0;
  // No light (past the hemisphere or the FoV) reads as the offset N alone.
  const auto excess = [&](double irradiance, double incidence) {
    return channel.received_power(a.distance_m, angles_of(irradiance, incidence)).value_or(channel.noise_w()) -
           cov.threshold_w;
  };
  const double tx_edge = std::nextafter(kPi / 2.0, 0.0);
  a.tx_max_rad = excess(tx_edge, 0.0) >= 0.0 ? tx_edge
                                             : solve_decreasing([&](double p) { return excess(p, 0.0); }, 0.0, tx_edge);
  const double rx_edge = std::nextafter(channel.fov_rad(), 0.0);
  a.rx_max_rad = excess(0.0, rx_edge) >= 0.0 ? channel.fov_rad()
                                             : solve_decreasing([&](double t) { return excess(0.0, t); }, 0.0, rx_edge);
  return a;
}

ErrorSummary summarize(std::vector<double> errors) {
  ErrorSummary s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum_sq = 0.0;
  for (double e : errors) sum_sq += e * e;
  s.rmse = std::sqrt(sum_sq / static_cast<double>(errors.size()));
  auto mid = errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2);
  std::nth_element(errors.begin(), mid, errors.end());
  s.median = *mid;
  s.max = *std::max_element(errors.begin(), errors.end());
  return s;
}

ScenarioResult run_scenario(const ScenarioSpec& spec, const std::function<void(int)>& progress) {
  if (spec.trials <= 0) throw std::invalid_argument("trials must be > 0");
  const auto start = std::chrono::steady_clock::now();
  const Channel channel = study_channel(spec.lambertian_order);
  const Coverage cov = coverage(channel, spec.max_path_loss_db);
  const TwoSampleSolver solver(channel);
  TwoSampleSolver::Options unfiltered_options;
  unfiltered_options.physical_filters = false;
  const TwoSampleSolver unfiltered(channel, unfiltered_options);

  const Motion motion = motion_of(spec.scenario);
  const bool with_noise = noisy(spec.scenario);
  const bool count_unfiltered = spec.scenario == Scenario::both_rotation;

  Rng rng = make_rng(spec.seed, spec.stream);
  GeometrySampler sampler(channel, cov, solver.options().rotation_threshold_rad);
  // White compass noise on each reading, no bias (seed §5.2.1: Gaussian, sigma = 5 deg, both nodes).
  std::optional<CompassNoise> tx_compass, rx_compass;
  if (with_noise) {
    tx_compass.emplace(0.0, spec.compass_sigma_rad, rng);
    rx_compass.emplace(0.0, spec.compass_sigma_rad, rng);
  }

  ScenarioResult r;
  r.scenario = spec.scenario;
  r.lambertian_order = spec.lambertian_order;
  r.trials = spec.trials;
  std::vector<double> preferred, nearest, range;
  preferred.reserve(static_cast<std::size_t>(spec.trials));
  nearest.reserve(static_cast<std::size_t>(spec.trials));
  range.reserve(static_cast<std::size_t>(spec.trials));
  long long roots_sum = 0, real_solutions_sum = 0;

  for (int trial = 0; trial < spec.trials; ++trial) {
    const Geometry g = sampler.draw(motion, rng);
    TwoSampleMeasurement m;
    m.led_yaw1 = with_noise ? tx_compass->measure(g.led_yaw1, rng) : g.led_yaw1;
    m.pd_yaw1 = with_noise ? rx_compass->measure(g.pd_yaw1, rng) : g.pd_yaw1;
    m.led_yaw2 = with_noise ? tx_compass->measure(g.led_yaw2, rng) : g.led_yaw2;
    m.pd_yaw2 = with_noise ? rx_compass->measure(g.pd_yaw2, rng) : g.pd_yaw2;
    m.rss1_w = g.rss1;
    m.rss2_w = g.rss2;
    if (motion == Motion::range) m.range_change_m = g.d2 - g.d1;

    const Eigen::Vector2d truth = g.d2 * Eigen::Vector2d(std::cos(g.bearing), std::sin(g.bearing));
    const TwoSampleSolution sol = solve(solver, motion, m);
    if (sol.status == SolveStatus::ok && !sol.candidates.empty()) {
      ++r.solved;
      const int n = static_cast<int>(sol.candidates.size());
      if (n == 1) ++r.unique;
      r.max_candidates = std::max(r.max_candidates, n);
      std::size_t best = 0;
      double best_error = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < sol.candidates.size(); ++i) {
        const double e = (sol.candidates[i].position - truth).norm();
        if (e < best_error) best_error = e, best = i;
      }
      if (best == 0) ++r.preferred_is_truth;
      if (best_error <= kTruthTolerance * g.d2) ++r.truth_found;
      preferred.push_back((sol.candidates.front().position - truth).norm());
      nearest.push_back(best_error);
      range.push_back(std::abs(sol.candidates.front().range_m - g.d2));
    }
    if (count_unfiltered) {
      const TwoSampleSolution all = unfiltered.solve_both_rotation(m);
      const int real_roots = all.roots_before_filters / 2;
      const int real_solutions = static_cast<int>(
          std::count_if(all.candidates.begin(), all.candidates.end(),
                        [](const TwoSampleCandidate& c) { return std::abs(c.angles1.irradiance) < kPi / 2.0; }));
      roots_sum += real_roots;
      real_solutions_sum += real_solutions;
      r.max_real_roots = std::max(r.max_real_roots, real_roots);
      r.max_real_solutions = std::max(r.max_real_solutions, real_solutions);
      if (real_roots == 1) ++r.one_real_root;
      if (real_solutions == 1) ++r.unique_unfiltered;
    }
    if ((trial + 1) % kProgressEvery == 0 && progress) progress(trial + 1);
  }
  if (progress) progress(spec.trials);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.preferred = summarize(std::move(preferred));
  r.nearest = summarize(std::move(nearest));
  r.range = summarize(std::move(range));
  if (count_unfiltered) {
    r.mean_real_roots = static_cast<double>(roots_sum) / spec.trials;
    r.mean_real_solutions = static_cast<double>(real_solutions_sum) / spec.trials;
  }
  return r;
}

}  // namespace v2vlp::study
