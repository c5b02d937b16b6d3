// The windowed least-squares estimator on arbitrary numbers: sensor configurations (accepted or
// refused at construction), both vehicles' beacons, readings, compass priors and starts, any of
// them NaN, inf or huge. It never throws on data, and a result marked ok or ambiguous carries a
// finite pose, finite alternatives and a covariance without NaN (that pose is what the
// localization service publishes).
//
// Layout: flags u8 (bit 0: raw sensor numbers instead of the default sensors; bit 1: the
// deployed default options instead of a small fan of starts; bit 2: raw beacon and reading times
// instead of a regular grid; bit 3: readings merged over 50 ms, as the service fits them),
// detector count u8 (% 3 + 1) and per detector (raw: area, gain, fov, noise, x, y, boresight
// f64), emitter count u8 (% 3 + 1) and per emitter (raw: power, order, x, y, boresight f64), then
// per vehicle (ego, neighbour) a beacon count u8 (% 12 + 1) and per beacon (time if bit 2, yaw,
// forward, left: f64), the reading count u8 (% 64) and per reading (time if bit 2: f64; detector,
// led: u8; rss: f64), the reference time, prior mean, prior sigma, compass white sigma (f64), a
// start count u8 (% 3) and per start x, y, heading (f64).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "fuzz_input.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/trajectory.hpp"
#include "v2vlp/localization/window_estimator.hpp"

namespace {

using namespace v2vlp;

constexpr double kBeaconPeriod = 0.05;  // 20 Hz on the regular grid
constexpr double kSamplePeriod = 0.01;  // 100 Hz readings

bool finite_state(const RelativeState& s) {
  return s.position.allFinite() && std::isfinite(s.heading) && std::abs(s.heading) <= kPi;
}

std::optional<LocalTrajectory> trajectory(fuzz::Input& in, bool raw_times) {
  std::vector<BeaconSample> beacons(in.u8() % 12 + 1);
  for (std::size_t k = 0; k < beacons.size(); ++k) {
    beacons[k].time_s = raw_times ? in.f64() : static_cast<double>(k) * kBeaconPeriod;
    beacons[k].yaw = in.f64();
    beacons[k].displacement = {in.f64(), in.f64()};
  }
  const double t_ref = beacons.back().time_s;
  try {
    return LocalTrajectory(beacons, std::isfinite(t_ref) ? t_ref : 0.0);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // unsorted or non-finite beacons: the matcher never hands those over
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const std::uint8_t flags = in.u8();
  const bool raw_sensors = flags & 1, deployed_options = flags & 2, raw_times = flags & 4, merged = flags & 8;

  VehicleConfig ego, neighbour;
  ego.station_id = 1;
  neighbour.station_id = 2;
  const int n_detectors = in.u8() % 3 + 1;
  for (int i = 0; i < n_detectors; ++i) {
    MountedDetector d;
    d.detector_id = static_cast<std::uint32_t>(i);
    d.detector.area_m2 = 39.7e-6;
    d.detector.fov_rad = deg_to_rad(70.0);
    d.detector.gain = 1.5 * 1.5 / std::pow(std::sin(d.detector.fov_rad), 2);
    d.mount = {2.25, 0.0};
    d.boresight_rad = deg_to_rad(35.0 * (i - 1));
    if (raw_sensors) {
      d.detector = {in.f64(), in.f64(), in.f64(), in.f64()};
      d.mount = {in.f64(), in.f64()};
      d.boresight_rad = in.f64();
    }
    ego.detectors.push_back(d);
  }
  const int n_emitters = in.u8() % 3 + 1;
  for (int i = 0; i < n_emitters; ++i) {
    MountedEmitter e{static_cast<std::uint32_t>(i), Emitter{1.0, 4.8}, Eigen::Vector2d(-2.25, 0.7 * (i - 1)), kPi};
    if (raw_sensors) {
      e.emitter = {in.f64(), in.f64()};
      e.mount = {in.f64(), in.f64()};
      e.boresight_rad = in.f64();
    }
    neighbour.emitters.push_back(e);
  }

  WindowEstimator::Options options;
  if (!deployed_options) {
    options.default_start_bearings = 6;
    options.refined_starts = 2;
    options.max_function_evaluations = 50;
  }
  if (merged) options.merge_readings_s = 0.05;
  std::optional<WindowEstimator> estimator;
  try {
    estimator.emplace(ego, ShotThermalParams::night(), options);
  } catch (const std::invalid_argument&) {
    return 0;  // invalid configuration: refused at construction, as documented
  }

  // estimate() throws std::invalid_argument for a neighbour emitter that forms no Channel with an
  // ego detector (invalid power/order, or K under- or overflowing; reported with the fuzzing
  // figures). The frame matcher refuses such emitters before any estimator sees them, so such
  // problems are not the estimator's input in the pipeline.
  for (const auto& e : neighbour.emitters)
    for (const auto& d : ego.detectors) {
      try {
        (void)Channel(e.emitter, d.detector);
      } catch (const std::invalid_argument&) {
        return 0;
      }
    }

  const auto ego_motion = trajectory(in, raw_times);
  const auto neighbour_motion = trajectory(in, raw_times);
  if (!ego_motion || !neighbour_motion) return 0;

  WindowProblem problem;
  problem.neighbour = &neighbour;
  problem.ego_motion = &*ego_motion;
  problem.neighbour_motion = &*neighbour_motion;
  const int n_obs = in.u8() % 64;
  for (int k = 0; k < n_obs; ++k) {
    RssObservation o;
    o.time_s = raw_times ? in.f64() : k * kSamplePeriod;
    o.detector_id = in.u8() % 4;  // ids 3 (and beyond the count) are unknown
    o.led_id = in.u8() % 4;
    o.rss_w = in.f64();
    problem.observations.push_back(o);
  }
  problem.reference_time_s = in.f64();
  problem.heading_prior_mean = in.f64();
  problem.heading_prior_sigma = in.f64();
  problem.compass_white_sigma = in.f64();
  std::vector<RelativeState> starts(in.u8() % 3);
  for (auto& s : starts) {
    s.position = {in.f64(), in.f64()};
    s.heading = in.f64();
  }

  const WindowEstimator::Result r = estimator->estimate(problem, starts);
  if (r.status == WindowEstimator::Status::ok || r.status == WindowEstimator::Status::ambiguous) {
    V2VLP_FUZZ_CHECK(finite_state(r.state));
    V2VLP_FUZZ_CHECK(!r.covariance.hasNaN());
    V2VLP_FUZZ_CHECK(r.observations_used > 0);
    for (const auto& alt : r.alternatives) V2VLP_FUZZ_CHECK(finite_state(alt));
  }
  V2VLP_FUZZ_CHECK(r.status != WindowEstimator::Status::ambiguous || !r.alternatives.empty());
  // The bound and the model at an arbitrary state: no crash, no exception.
  const RelativeState probe = starts.empty() ? r.state : starts.front();
  (void)estimator->crlb(problem, probe);
  for (const auto& o : problem.observations) (void)estimator->predict(problem, o, probe);
  return 0;
}
