// Time per solve of each two-sample method (seed 000 §4). The measurements are random admissible
// cases computed with the channel model before the timed loop; the loop cycles through them, so
// the numbers are averages over geometries, not one lucky case.
//
//   v2vlp_bench_solvers [--benchmark_filter=...]   (argument: Lambertian order m x 10)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/two_sample.hpp"

namespace {

using namespace v2vlp;

// Cases per method and order: enough that the branch predictor cannot learn one geometry.
constexpr int kCases = 1024;
// Distances drawn in this range [m]: well inside any coverage of the link below.
constexpr double kMinDistanceM = 0.5, kMaxDistanceM = 5.0;
// Links weaker than the study's 20 dB path loss (cos^m(phi) cos(theta) (1 m / d)^2 < 1e-2) are drawn
// again: below any receiver's sensitivity, their readings drown in the offset N's rounding.
constexpr double kMinPathGain = 1e-2;
// Rotations below this are drawn again: the dispatcher would call them "no rotation".
constexpr double kMinRotationRad = 1e-2;
constexpr double kMinRangeChangeM = 0.05;

enum class Method { rx, tx, both, range };

Channel bench_channel(double m) {
  Emitter e;
  e.power_w = 1.0;
  e.lambertian_order = m;
  Detector d;
  d.area_m2 = 1e-4;
  d.fov_rad = deg_to_rad(80.0);
  d.noise_w = 1e-9;
  return Channel(e, d);
}

// Angles uniform over the admissible ranges (LED hemisphere, photodiode FoV); only the angles the
// method lets change differ between the samples.
std::vector<TwoSampleMeasurement> make_cases(const Channel& ch, Method method, std::uint64_t seed) {
  Rng rng(seed);
  std::uniform_real_distribution<double> phi(-kPi / 2.0, kPi / 2.0), theta(-ch.fov_rad(), ch.fov_rad()),
      bearing(-kPi, kPi), dist(kMinDistanceM, kMaxDistanceM);
  std::vector<TwoSampleMeasurement> cases;
  while (static_cast<int>(cases.size()) < kCases) {
    const double b = bearing(rng), p1 = phi(rng), t1 = theta(rng);
    const double p2 = (method == Method::tx || method == Method::both) ? phi(rng) : p1;
    const double t2 = (method == Method::rx || method == Method::both) ? theta(rng) : t1;
    if ((method == Method::tx || method == Method::both) && std::abs(p2 - p1) < kMinRotationRad) continue;
    if ((method == Method::rx || method == Method::both) && std::abs(t2 - t1) < kMinRotationRad) continue;
    const double d1 = dist(rng);
    const double d2 = method == Method::range ? dist(rng) : d1;
    if (method == Method::range && std::abs(d2 - d1) < kMinRangeChangeM) continue;
    TwoSampleMeasurement m;
    m.led_yaw1 = wrap_pi(b + kPi - p1);
    m.led_yaw2 = wrap_pi(b + kPi - p2);
    m.pd_yaw1 = wrap_pi(b - t1);
    m.pd_yaw2 = wrap_pi(b - t2);
    const auto r1 = ch.received_power(d1, link_angles(b, m.led_yaw1, m.pd_yaw1));
    const auto r2 = ch.received_power(d2, link_angles(b, m.led_yaw2, m.pd_yaw2));
    if (!r1 || !r2) continue;
    const double floor_w = ch.noise_w() + kMinPathGain * ch.k();  // P at the path-loss limit (1 m reference)
    if (*r1 < floor_w || *r2 < floor_w) continue;
    m.rss1_w = *r1;
    m.rss2_w = *r2;
    if (method == Method::range) m.range_change_m = d2 - d1;
    cases.push_back(m);
  }
  return cases;
}

template <class Solve>
void run(benchmark::State& state, Method method, const TwoSampleSolver::Options& options, Solve solve) {
  const double m = static_cast<double>(state.range(0)) / 10.0;
  const Channel ch = bench_channel(m);
  const TwoSampleSolver solver(ch, options);
  const auto cases = make_cases(ch, method, 12345);
  std::size_t i = 0;
  long long candidates = 0, failures = 0;
  for (auto _ : state) {
    const TwoSampleSolution s = solve(solver, cases[i]);
    benchmark::DoNotOptimize(s.candidates.data());
    candidates += static_cast<long long>(s.candidates.size());
    failures += s.status != SolveStatus::ok;
    if (++i == cases.size()) i = 0;
  }
  state.counters["m"] = m;
  state.counters["candidates"] = benchmark::Counter(static_cast<double>(candidates), benchmark::Counter::kAvgIterations);
  state.counters["not_ok"] = benchmark::Counter(static_cast<double>(failures), benchmark::Counter::kAvgIterations);
}

void BM_RxRotation(benchmark::State& state) {
  run(state, Method::rx, {}, [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve_rx_rotation(m); });
}
void BM_TxRotation(benchmark::State& state) {
  run(state, Method::tx, {}, [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve_tx_rotation(m); });
}
void BM_BothRotation(benchmark::State& state) {
  run(state, Method::both, {},
      [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve_both_rotation(m); });
}
// Without the physical filters the whole circle is scanned (seed 000 Fig. 7 counts).
void BM_BothRotationUnfiltered(benchmark::State& state) {
  TwoSampleSolver::Options o;
  o.physical_filters = false;
  run(state, Method::both, o,
      [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve_both_rotation(m); });
}
void BM_RangeChange(benchmark::State& state) {
  run(state, Method::range, {},
      [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve_range_change(m); });
}
// The dispatcher on both-rotation data: its overhead over the direct call.
void BM_DispatchBothRotation(benchmark::State& state) {
  run(state, Method::both, {}, [](const TwoSampleSolver& s, const TwoSampleMeasurement& m) { return s.solve(m); });
}

// Lambertian orders 1 (the seed's LED), 4.7 (non-integer, near the 4.8 of a 30 deg half-power
// semi-angle) and 10, passed as m x 10.
#define V2VLP_ORDERS ArgName("m_x10")->Arg(10)->Arg(47)->Arg(100)
BENCHMARK(BM_RxRotation)->V2VLP_ORDERS;
BENCHMARK(BM_TxRotation)->V2VLP_ORDERS;
BENCHMARK(BM_BothRotation)->V2VLP_ORDERS->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BothRotationUnfiltered)->V2VLP_ORDERS->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RangeChange)->V2VLP_ORDERS;
BENCHMARK(BM_DispatchBothRotation)->Arg(47)->Unit(benchmark::kMicrosecond);

}  // namespace
