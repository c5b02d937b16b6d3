// Time of one window update of the windowed estimator: a 1 s window at 100 Hz of two tail lights
// seen by one front photodiode (202 readings), warm-started from the previous estimate as a
// tracking service does, and cold-started from the default fan of starts. Nuisance states: 0 none
// (headings and odometry exact), 1 the compasses' white noise (4 states), 2 that and the
// odometry's random walk (4 + 8 states, as the localization service runs it).
#include <benchmark/benchmark.h>

#include <memory>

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

// The tracker's update as the service runs it: each window slides by step samples (1: every
// sample, 10: the service's 0.1 s update period) over one drive with the service's noise
// (receiver, compasses, odometry), and is started from the previous result carried by the
// odometry (WindowEstimator::update). The windows and their trajectories are built beforehand;
// only the update is timed, cycling through 50 windows. merge_ms: the readings of each pair
// fitted as their means over buckets of that length (WindowEstimator::Options::merge_readings_s;
// 50 as the service runs it, 0 every reading its own row).
void BM_WindowTrackSliding(benchmark::State& state) {
  const bool multiface = state.range(0) != 0;
  const int nuisance = static_cast<int>(state.range(1)), step = static_cast<int>(state.range(2));
  WindowEstimator::Options options;
  options.merge_readings_s = 1e-3 * static_cast<double>(state.range(3));  // the service's: 50 ms
  const Scene s = Fixture::make(multiface);
  Rng rng(1);
  const auto noise = testing::default_noise_night();
  const double white = deg_to_rad(0.5);
  const CompassNoise compass(0.0, white, rng);
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  const double per_sample = odometry.odometry_sigma_m(s.sample_period);
  constexpr int kWindows = 51;
  const auto windows = testing::sliding_windows(s, kWindows, step, &noise, &rng, nuisance >= 1 ? &compass : nullptr,
                                                nuisance >= 2 ? &odometry : nullptr);
  const WindowEstimator est(s.ego, noise, options);
  struct Window {
    LocalTrajectory ego, nb;
    WindowProblem p;
  };
  std::vector<std::unique_ptr<Window>> ws;
  for (const auto& w : windows) {
    auto x = std::make_unique<Window>(Window{LocalTrajectory(w.ego_beacons, w.t_ref), LocalTrajectory(w.nb_beacons, w.t_ref), {}});
    x->p.neighbour = &s.neighbour;
    x->p.ego_motion = &x->ego;
    x->p.neighbour_motion = &x->nb;
    x->p.observations = w.observations;
    x->p.reference_time_s = w.t_ref;
    x->p.heading_prior_mean = w.truth.heading;
    x->p.heading_prior_sigma = deg_to_rad(0.5);
    x->p.compass_white_sigma = nuisance >= 1 ? white : 0.0;
    x->p.odometry_variance_rate = nuisance >= 2 ? 2.0 * per_sample * per_sample / s.sample_period : 0.0;
    ws.push_back(std::move(x));
  }
  // Each window's carried start from the previous window's result (as the service keeps it).
  std::vector<WindowEstimator::Carried> carried(ws.size());
  WindowEstimator::Result previous = est.estimate(ws[0]->p, {windows[0].truth});
  for (std::size_t i = 1; i < ws.size(); ++i) {
    carried[i].state = carry_relative_state(previous.state, windows[i - 1].t_ref, ws[i]->ego, ws[i]->nb);
    carried[i].nuisance = previous.nuisance;
    previous = est.update(ws[i]->p, carried[i]);
  }
  std::size_t i = 1;
  int tracked = 0, updates = 0;
  long linearisations = 0;
  double chi2_per_dof = 0.0;
  for (auto _ : state) {
    const auto r = est.update(ws[i]->p, carried[i]);
    tracked += r.tracked ? 1 : 0;
    chi2_per_dof += r.chi2 / std::max(1, r.degrees_of_freedom);
    linearisations += r.evaluations;
    ++updates;
    benchmark::DoNotOptimize(r);
    i = i + 1 < ws.size() ? i + 1 : 1;
  }
  state.counters["readings"] = static_cast<double>(ws[1]->p.observations.size());
  state.counters["tracked"] = static_cast<double>(tracked) / std::max(1, updates);
  state.counters["chi2_per_dof"] = chi2_per_dof / std::max(1, updates);
  // Evaluations of the window's normal equations per update (the tracked path: one per step).
  state.counters["linearisations"] = static_cast<double>(linearisations) / std::max(1, updates);
}
BENCHMARK(BM_WindowTrackSliding)
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {1, 10}, {0, 50}})
    ->ArgNames({"multiface", "nuisance", "step", "merge_ms"})
    ->Unit(benchmark::kMicrosecond);

void BM_TrajectoryFromBeacons(benchmark::State& state) {
  Fixture f(false);
  const auto beacons = f.s.beacons(f.s.ego_motion);
  for (auto _ : state) benchmark::DoNotOptimize(LocalTrajectory(beacons, f.s.t_ref));
}
BENCHMARK(BM_TrajectoryFromBeacons)->Unit(benchmark::kMicrosecond);

}  // namespace
