#pragma once
// Publishes the bridge's output on the v2vlp DDS topics (built only with V2VLP_WITH_DDS):
// beacons on v2vlp/beacon (with each station's LEDs), photodiode samples on v2vlp/photodiode,
// ground truth on v2vlp/ground_truth, through the participants library's publishers attached
// to a DomainParticipant the caller owns. Times travel in the payload as simulation time.

#include <cstdint>
#include <map>
#include <vector>

#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"

namespace v2vlp::sim_bridge {

class DdsSink final : public BridgeSink {
 public:
  // Throws std::runtime_error (from the publishers) naming the DDS step that failed.
  explicit DdsSink(eprosima::fastdds::dds::DomainParticipant& participant);

  void on_vehicle_appeared(const VehicleAppeared& e) override;
  void on_vehicle_disappeared(const VehicleDisappeared& e) override;
  void on_beacon(const Beacon& b) override;
  void on_photodiode_sample(const PhotodiodeSample& s) override;
  void on_ground_truth(const GroundTruth& g) override;

  // Samples DDS refused (each also logged by Fast DDS), per topic.
  struct Rejected {
    std::uint64_t beacons = 0, samples = 0, truth = 0, stations = 0;
    std::uint64_t total() const { return beacons + samples + truth + stations; }
  };
  const Rejected& rejected() const { return rejected_; }
  // Readers matched by the beacon and the photodiode writer (discovery: `v2vlp bridge --wait-for-readers`).
  int matched_beacon_readers() const { return beacons_.matched_readers(); }
  int matched_photodiode_readers() const { return photodiodes_.matched_readers(); }
  // Beacon as the participants library carries it (exposed for tests).
  static participants::BeaconData to_beacon_data(const Beacon& b, const std::vector<MountedEmitter>& emitters);

 private:
  participants::BeaconPublisher beacons_;
  participants::PhotodiodePublisher photodiodes_;
  participants::GroundTruthPublisher truth_;
  participants::StationInfoPublisher stations_;
  std::map<std::uint32_t, std::vector<MountedEmitter>> emitters_;
  Rejected rejected_;
};

}  // namespace v2vlp::sim_bridge
