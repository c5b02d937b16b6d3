// The bridge publishing a few seconds of `highway` over real Fast DDS (two participants in
// this process on a domain of their own): what a subscriber receives is what the bridge made.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "test_domain.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"
#include "v2vlp/sim_bridge/dds_sink.hpp"

namespace v2vlp::sim_bridge {
namespace {

using namespace std::chrono_literals;
// participants/tests take offsets 0..199 of the domain range; this binary the next ones.
constexpr int kBinaryOffset = 200;
// Discovery in one process (shared memory) takes well under a second; this only bounds a failure.
constexpr auto kMatchTimeout = 10s;

using v2vlp::test::wait_until;

struct Emitted : BridgeSink {
  std::map<std::tuple<std::uint32_t, double>, Beacon> beacons;
  std::map<std::tuple<std::uint32_t, double>, GroundTruth> truth;
  std::size_t samples = 0;
  void on_beacon(const Beacon& b) override { beacons[{b.station_id, b.time_s}] = b; }
  void on_ground_truth(const GroundTruth& g) override { truth[{g.station_id, g.time_s}] = g; }
  void on_photodiode_sample(const PhotodiodeSample&) override { ++samples; }
  void on_vehicle_appeared(const VehicleAppeared& e) override { present[e.station_id] = e.description; }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override {
    present.erase(e.station_id);
    ++departed;
  }
  std::map<std::uint32_t, VehicleDescription> present;
  std::size_t departed = 0;
};

// A scenario stepped by the bridge, whose output goes both to `emitted` and over DDS.
struct BridgeRun {
  std::unique_ptr<TrafficSimulation> sumo;
  Bridge bridge;
  Emitted emitted;
  DdsSink dds;
  BridgeRun(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& scenario)
      : sumo(make_libsumo_simulation(options(scenario))), bridge(*sumo, BridgeConfig{}), dds(participant) {
    bridge.add_sink(emitted);
    bridge.add_sink(dds);
  }
  static LibsumoOptions options(const std::string& scenario) {
    LibsumoOptions o;
    o.sumocfg = std::string(V2VLP_SCENARIOS_DIR) + "/" + scenario + "/" + scenario + ".sumocfg";
    return o;
  }
};

TEST(BridgeOverDds, PublishesBeaconsSamplesAndTruthThatASubscriberReceivesUnchanged) {
  participants::load_profiles(std::string(V2VLP_TEST_PROFILES));
  const int domain = test::test_domain_id(kBinaryOffset);
  participants::OwnedParticipant bridge_participant(domain), app_participant(domain);

  std::mutex m;
  std::vector<msg::Beacon> beacons;
  std::vector<msg::GroundTruth> truth;
  std::size_t samples = 0;
  participants::BeaconSubscription beacon_sub(app_participant.get(), [&](const msg::Beacon& b) {
    std::lock_guard<std::mutex> lock(m);
    beacons.push_back(b);
  });
  participants::GroundTruthSubscription truth_sub(app_participant.get(), [&](const msg::GroundTruth& g) {
    std::lock_guard<std::mutex> lock(m);
    truth.push_back(g);
  });
  participants::PhotodiodeSubscription pd_sub(app_participant.get(), [&](const msg::PhotodiodeSample&) {
    std::lock_guard<std::mutex> lock(m);
    ++samples;
  });

  BridgeRun run(bridge_participant.get(), "highway");
  Bridge& bridge = run.bridge;
  const Emitted& emitted = run.emitted;
  const DdsSink& dds = run.dds;
  ASSERT_TRUE(wait_until([&] {
    return beacon_sub.matched_writers() > 0 && truth_sub.matched_writers() > 0 && pd_sub.matched_writers() > 0;
  }, kMatchTimeout));
  // Beacons are BEST_EFFORT with a history of one per station: pace the bridge a little so
  // that the reader's thread keeps up (the `bridge` command's --realtime does this for real).
  while (bridge.time_s() < 8.0 - 1e-9) {
    bridge.step();
    std::this_thread::sleep_for(2ms);
  }
  wait_until([&] {
    std::lock_guard<std::mutex> lock(m);
    return beacons.size() >= emitted.beacons.size() && truth.size() >= emitted.truth.size();
  }, 2s);
  EXPECT_EQ(dds.rejected().beacons, 0u);
  EXPECT_EQ(dds.rejected().truth, 0u);
  // Photodiode samples are keyed per (rx, detector, tx, LED): hundreds of instances, which the
  // writer profile must allow (Fast DDS's default resource limits allow 10).
  EXPECT_EQ(dds.rejected().samples, 0u);
  {
    std::lock_guard<std::mutex> lock(m);
    std::printf("photodiode samples: %zu made, %zu received; beacons: %zu made, %zu received\n", emitted.samples,
                samples, emitted.beacons.size(), beacons.size());
  }

  std::lock_guard<std::mutex> lock(m);
  ASSERT_FALSE(beacons.empty());
  ASSERT_FALSE(truth.empty());
  EXPECT_GT(samples, 0u);
  // Most arrive (best effort); every one that arrives is exactly what the bridge made.
  EXPECT_GE(beacons.size() * 2, emitted.beacons.size());
  for (const msg::Beacon& b : beacons) {
    const auto it = emitted.beacons.find({b.station_id(), b.time_s()});
    ASSERT_NE(it, emitted.beacons.end()) << "station " << b.station_id() << " t=" << b.time_s();
    const Beacon& e = it->second;
    EXPECT_DOUBLE_EQ(b.heading_deg(), e.heading_deg);
    EXPECT_DOUBLE_EQ(b.heading_std_deg(), e.heading_sigma_deg);
    EXPECT_DOUBLE_EQ(b.speed_mps(), e.speed_mps);
    EXPECT_DOUBLE_EQ(b.disp_forward_m(), e.displacement_valid ? e.disp_forward_m : 0.0);
    EXPECT_EQ(b.disp_std_m() < 0.0, !e.displacement_valid);
    EXPECT_DOUBLE_EQ(b.length_m(), 4.5);
    ASSERT_EQ(b.emitters().size(), 4u);
    EXPECT_NEAR(b.emitters()[0].boresight_deg(), 180.0, 1e-9);  // tail light
    EXPECT_DOUBLE_EQ(b.emitters()[0].x_m(), -2.25);
    EXPECT_DOUBLE_EQ(b.emitters()[2].power_w(), 2.0);           // headlight
  }
  for (const msg::GroundTruth& g : truth) {
    const auto it = emitted.truth.find({g.station_id(), g.time_s()});
    ASSERT_NE(it, emitted.truth.end());
    EXPECT_DOUBLE_EQ(g.x_m(), it->second.pose.position.x());
    EXPECT_DOUBLE_EQ(g.y_m(), it->second.pose.position.y());
    EXPECT_DOUBLE_EQ(g.heading_deg(), it->second.heading_deg);
  }
}

// The SUMO id behind each station id, on v2vlp/station_info: a participant that joins after the
// vehicles appeared still gets one sample per vehicle present (TRANSIENT_LOCAL), and none for a
// vehicle that left (disposed).
TEST(BridgeOverDds, PublishesEachPresentStationsSumoIdentityToLateJoiners) {
  participants::load_profiles(std::string(V2VLP_TEST_PROFILES));
  const int domain = test::test_domain_id(kBinaryOffset);
  participants::OwnedParticipant bridge_participant(domain);
  BridgeRun run(bridge_participant.get(), "urban");
  Bridge& bridge = run.bridge;
  const Emitted& emitted = run.emitted;
  const DdsSink& dds = run.dds;
  while (bridge.time_s() < 60.0 - 1e-9) bridge.step();
  ASSERT_FALSE(emitted.present.empty());
  std::printf("%zu vehicles present, %zu departed\n", emitted.present.size(), emitted.departed);
  ASSERT_GT(emitted.departed, 0u) << "the disposal needs a vehicle that left";
  EXPECT_EQ(dds.rejected().stations, 0u);

  participants::OwnedParticipant late(domain);
  std::mutex m;
  std::map<std::uint32_t, msg::StationInfo> received;
  participants::StationInfoSubscription sub(late.get(), [&](const msg::StationInfo& s) {
    std::lock_guard<std::mutex> lock(m);
    received[s.station_id()] = s;
  });
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(m);
    return received.size() >= emitted.present.size();
  }, kMatchTimeout)) << received.size() << " of " << emitted.present.size();
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(received.size(), emitted.present.size()) << "a departed vehicle's identity must not reach a late joiner";
  for (const auto& [id, d] : emitted.present) {
    const auto it = received.find(id);
    ASSERT_NE(it, received.end()) << "station " << id;
    EXPECT_EQ(it->second.sumo_id(), d.sumo_id);
    EXPECT_EQ(it->second.vehicle_type(), d.type_id);
    EXPECT_EQ(it->second.vehicle_class(), d.vehicle_class);
    EXPECT_DOUBLE_EQ(it->second.length_m(), d.length_m);
  }
}

}  // namespace
}  // namespace v2vlp::sim_bridge
