// Time of one window update of the windowed estimator: a 1 s window at 100 Hz of two tail lights
// seen by one front photodiode (202 readings), warm-started from the previous estimate as a
// tracking service does, and cold-started from the default fan of starts. Nuisance states: 0 none
// (headings and odometry exact), 1 the compasses' white noise (4 states), 2 that and the
// odometry's random walk (4 + 8 states, as the localization service runs it).
#include <benchmark/benchmark.h>

#include "../localization/tests/window_sim.hpp"

namespace {
using namespace v2vlp;
using v2vlp::testing::Motion;
using v2vlp::testing::Scene;

struct Fixture {
  Scene s;
  LocalTrajectory ego, nb;
  WindowProblem p;
  WindowEstimator est;
  static Scene make(bool multiface) {
    Scene s;
    s.ego = testing::car_with_front_receiver(1, multiface);
    s.neighbour = testing::car_with_tail_lights(2);
    s.ego_motion = Motion{{0, 0}, 0.3, 12.0, 0.05};
    const Pose2 e = s.ego_motion.at(s.t_ref);
    Motion nb{{0, 0}, 0.0, 11.0, -0.02};
    nb.yaw0 = e.yaw + 0.05 + 0.02 * s.t_ref;
    nb.p0 = e.to_world(Eigen::Vector2d(12.5, 0.8)) - nb.at(s.t_ref).position;
    s.neighbour_motion = nb;
    return s;
  }
  explicit Fixture(bool multiface, int nuisance = 0)
      : s(make(multiface)), ego(s.beacons(s.ego_motion), s.t_ref), nb(s.beacons(s.neighbour_motion), s.t_ref),
        est(s.ego, testing::default_noise_night()) {
    Rng rng(1);
    const auto noise = testing::default_noise_night();
    p.neighbour = &s.neighbour;
    p.ego_motion = &ego;
    p.neighbour_motion = &nb;
    p.observations = s.observations(&noise, &rng);
    p.reference_time_s = s.t_ref;
    p.heading_prior_mean = s.truth().heading;
    p.heading_prior_sigma = deg_to_rad(0.5);
    p.compass_white_sigma = nuisance >= 1 ? deg_to_rad(0.5) : 0.0;
    // Issue 6's odometry: 1 mm per axis per 50 ms beacon and vehicle.
    p.odometry_variance_rate = nuisance >= 2 ? 2.0 * 1e-6 / 0.05 : 0.0;
  }
};

void BM_WindowUpdateWarmStart(benchmark::State& state) {
  Fixture f(state.range(0) != 0, static_cast<int>(state.range(1)));
  const RelativeState start = f.s.truth();
  for (auto _ : state) benchmark::DoNotOptimize(f.est.estimate(f.p, {start}));
  state.counters["readings"] = static_cast<double>(f.p.observations.size());
}
BENCHMARK(BM_WindowUpdateWarmStart)->ArgsProduct({{0, 1}, {0, 1, 2}})->ArgNames({"multiface", "nuisance"})->Unit(benchmark::kMicrosecond);

void BM_WindowUpdateColdStart(benchmark::State& state) {
  Fixture f(state.range(0) != 0, static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(f.est.estimate(f.p));
  state.counters["readings"] = static_cast<double>(f.p.observations.size());
}
BENCHMARK(BM_WindowUpdateColdStart)->ArgsProduct({{0, 1}, {0, 1, 2}})->ArgNames({"multiface", "nuisance"})->Unit(benchmark::kMicrosecond);

void BM_TrajectoryFromBeacons(benchmark::State& state) {
  Fixture f(false);
  const auto beacons = f.s.beacons(f.s.ego_motion);
  for (auto _ : state) benchmark::DoNotOptimize(LocalTrajectory(beacons, f.s.t_ref));
}
BENCHMARK(BM_TrajectoryFromBeacons)->Unit(benchmark::kMicrosecond);

}  // namespace
