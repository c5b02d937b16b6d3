// Throughput of one vehicle's localization pipeline as LocalizationService runs it: FrameMatcher,
// then the two-sample and the windowed estimators side by side, on the service's default
// options (two_sample:0: the windowed estimator alone, as a service configured with
// `estimators = {"window"}` runs it, without the baselines); the DDS transport left out (its
// cost is the latency benchmark's). Input: SUMO's urban scenario (the first 20 s, the bridge's
// default sensors and noise), recorded once; each iteration replays every vehicle's stream (all
// beacons, its own photodiode samples) through a fresh pipeline of that vehicle, one after the
// other on one thread. unaligned:1 records the scenario with every vehicle's beacons at a phase
// of its own (BridgeConfig::unaligned_beacon_clocks), as on real cars.
//
// Counters per second of CPU time: neighbour_updates (one neighbour's estimate renewed: its
// window fit and its snapshot, at most 10 Hz per neighbour) and samples (photodiode samples
// matched and fed to the estimators). Issue 6 asks for >= 10,000 neighbour-updates/s on one core.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "v2vlp/participants/estimator.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"
#include "v2vlp/sim_bridge/dds_sink.hpp"

namespace {
using namespace v2vlp;
namespace sb = v2vlp::sim_bridge;
namespace vp = v2vlp::participants;

struct Recording final : sb::BridgeSink {
  std::vector<VehicleConfig> vehicles;
  std::vector<std::variant<vp::BeaconData, vp::PhotodiodeData>> events;  // in the bridge's order
  std::map<std::uint32_t, std::vector<MountedEmitter>> emitters;
  void on_vehicle_appeared(const sb::VehicleAppeared& e) override {
    vehicles.push_back(e.config);
    emitters[e.station_id] = e.config.emitters;
  }
  void on_beacon(const sb::Beacon& b) override { events.emplace_back(sb::DdsSink::to_beacon_data(b, emitters.at(b.station_id))); }
  void on_photodiode_sample(const sb::PhotodiodeSample& s) override {
    events.emplace_back(vp::PhotodiodeData{s.rx_station_id, s.detector_id, s.tx_station_id, s.led_id, s.time_s, s.rss_w});
  }
};

const Recording& urban(sb::FleetKind fleet, bool unaligned_clocks) {
  static std::map<std::pair<sb::FleetKind, bool>, std::unique_ptr<Recording>> cache;
  auto& r = cache[{fleet, unaligned_clocks}];
  if (!r) {
    r = std::make_unique<Recording>();
    sb::LibsumoOptions o;
    o.sumocfg = std::string(V2VLP_SCENARIOS_DIR) + "/urban/urban.sumocfg";
    auto sumo = sb::make_libsumo_simulation(o);
    sb::BridgeConfig config;
    config.fleet = fleet;
    config.unaligned_beacon_clocks = unaligned_clocks;
    sb::Bridge bridge(*sumo, config);
    bridge.add_sink(*r);
    bridge.run_until(20.0);
  }
  return *r;
}

void BM_ServicePipelineUrban(benchmark::State& state) {
  const sb::FleetKind fleet = state.range(0) != 0 ? sb::FleetKind::multiface : sb::FleetKind::single;
  const Recording& rec = urban(fleet, /*unaligned_clocks=*/state.range(2) != 0);
  const bool two_sample = state.range(1) != 0;
  vp::EstimatorStats total;
  std::uint64_t matched = 0;
  for (auto _ : state) {
    for (const VehicleConfig& ego : rec.vehicles) {
      vp::FrameMatcher matcher(ego, {}, [](const std::string&) {});
      std::vector<std::unique_ptr<vp::PoseEstimator>> list;
      if (two_sample) list.push_back(std::make_unique<vp::TwoSampleEstimator>());
      list.push_back(std::make_unique<vp::WindowPoseEstimator>(ego));
      vp::CompositeEstimator estimator(std::move(list));
      auto feed = [&](const std::vector<vp::MatchedSample>& ms) {
        for (const auto& m : ms) benchmark::DoNotOptimize(estimator.add(m));
        matched += ms.size();
      };
      for (const auto& e : rec.events) {
        if (const auto* b = std::get_if<vp::BeaconData>(&e)) feed(matcher.add_beacon(*b));
        else if (const auto& s = std::get<vp::PhotodiodeData>(e); s.rx_station_id == ego.station_id) feed(matcher.add_sample(s));
      }
      total += estimator.stats();
    }
  }
  state.counters["neighbour_updates"] = benchmark::Counter(static_cast<double>(total.updates), benchmark::Counter::kIsRate);
  state.counters["samples"] = benchmark::Counter(static_cast<double>(matched), benchmark::Counter::kIsRate);
  state.counters["vehicles"] = static_cast<double>(rec.vehicles.size());
}
BENCHMARK(BM_ServicePipelineUrban)
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    // Each vehicle's beacons at a phase of its own (BridgeConfig::unaligned_beacon_clocks): the
    // service bridges the steps that cross a neighbour's beacon.
    ->Args({0, 1, 1})
    ->Args({0, 0, 1})
    ->ArgNames({"multiface", "two_sample", "unaligned"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
