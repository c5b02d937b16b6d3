#pragma once
// A content filter for v2vlp/beacon that keeps the beacons one localization service can use: its
// own vehicle's and those of the neighbours whose light it has seen lately. Every other station's
// beacons are dropped where they arrive, before the reader's history, listener and frame matcher:
// with N vehicles every service would otherwise take N beacons per beacon period, N^2 in all, of
// which it matches a handful (the scale benchmark, README "Scale").
//
// The set changes with every neighbour that comes into or goes out of sight, so it is not an
// expression parameter (a new parameter set is a discovery announcement): each filter registers
// a filter class of its own on the participant, whose instance reads this object's set. A writer
// never knows that class, so filtering is always on the reader's side.
//
// A neighbour's first samples find no beacon of it (counted by the frame matcher as
// unknown_neighbour) until its next beacon arrives: about one beacon period per neighbour that
// comes into sight.

#include <cstdint>
#include <memory>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace v2vlp::participants {

class BeaconStationFilterFactory;

struct BeaconStationFilterOptions {
  // A neighbour's beacons pass until this much sample time after its last sample [s] (the set is
  // pruned once per second of sample time, so up to a second more): light that flickers (a car
  // passing between) keeps its beacons. > 0.
  double keep_s = 2.0;
  void validate() const;  // throws std::invalid_argument naming the field
};

inline constexpr const char* kBeaconStationFilterExpression = "station_id IN (ego, neighbours in sight)";

class BeaconStationFilter {
 public:
  // Registers this filter's class on the participant. Throws std::invalid_argument on invalid
  // options, std::runtime_error when Fast DDS refuses the registration.
  BeaconStationFilter(eprosima::fastdds::dds::DomainParticipant& participant, std::uint32_t ego,
                      BeaconStationFilterOptions options = {});
  // Unregisters the class: delete the ContentFilteredTopic that uses it first.
  ~BeaconStationFilter();
  BeaconStationFilter(const BeaconStationFilter&) = delete;
  BeaconStationFilter& operator=(const BeaconStationFilter&) = delete;

  // The filter class name for create_contentfilteredtopic (with kBeaconStationFilterExpression
  // and no parameters).
  const std::string& class_name() const { return class_name_; }
  // A sample of `station`'s light at source time time_s: its beacons pass from now on.
  void saw(std::uint32_t station, double time_s);
  // Whether a beacon of `station` passes now (thread-safe, as saw()).
  bool passes(std::uint32_t station) const;

  struct State;

 private:
  eprosima::fastdds::dds::DomainParticipant& participant_;
  std::string class_name_;
  std::shared_ptr<State> state_;
  std::unique_ptr<BeaconStationFilterFactory> factory_;
};

}  // namespace v2vlp::participants
