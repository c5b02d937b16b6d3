#pragma once
// Writers an application attaches to its own DomainParticipant. RAII: each constructor creates a
// Publisher and a DataWriter (QoS from the named XML profile) and throws std::runtime_error naming
// the step that failed; the destructor deletes exactly those. Topics and types are shared through
// Topics::attach. One publisher serves any number of stations (the topics are keyed by station):
// an in-vehicle application publishes its own, the SUMO bridge every simulated vehicle's.

#include <cstdint>
#include <memory>
#include <string>

#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/profiles.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataWriter;
class Publisher;
}  // namespace eprosima::fastdds::dds

namespace v2vlp::participants {

class Topics;

namespace detail {
// A Publisher + DataWriter on one of the v2vlp topics.
class WriterEndpoint {
 public:
  enum class Kind { beacon, photodiode, relative_pose, ground_truth, station_info, absolute_pose };
  // filter_for_readers = false: no writer-side content filtering (DataWriterQos
  // writer_resource_limits().reader_filters_allocation.maximum = 0, which has no XML form).
  WriterEndpoint(eprosima::fastdds::dds::DomainParticipant& participant, Kind kind, const std::string& profile,
                 bool filter_for_readers = true);
  ~WriterEndpoint();
  WriterEndpoint(const WriterEndpoint&) = delete;
  WriterEndpoint& operator=(const WriterEndpoint&) = delete;
  eprosima::fastdds::dds::DataWriter& writer() const { return *writer_; }
  int matched_readers() const;

 private:
  std::shared_ptr<Topics> topics_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};
}  // namespace detail

// This vehicle's beacons (heading, displacement, LED parameters) on "v2vlp/beacon".
class BeaconPublisher {
 public:
  explicit BeaconPublisher(eprosima::fastdds::dds::DomainParticipant& participant,
                           const std::string& writer_profile = profile::beacon_writer);
  // False when DDS refused the sample (logged by Fast DDS); never throws on data.
  bool publish(const BeaconData& beacon);
  // The station's beacons end (its vehicle left): readers see the instance disposed and drop
  // it at once instead of waiting for their history to expire. False when DDS refused.
  bool dispose(std::uint32_t station_id);
  int matched_readers() const { return endpoint_.matched_readers(); }

 private:
  detail::WriterEndpoint endpoint_;
};

// Photodiode readings (a sensor driver, a replay, or the simulator) on "v2vlp/photodiode".
class PhotodiodePublisher {
 public:
  // filter_for_readers: evaluate each reader's receiver filter (rx_station_filter.hpp) here and
  // send a sample to its receiver's reader only (Fast DDS's writer-side filtering; the default).
  // false: send every sample to every reader's locator and let the readers filter. A writer that
  // serves hundreds of filtered readers (the SUMO bridge) is cheaper so: writer-side filtering
  // costs a pass over every matched reader per sample (README, Scale).
  explicit PhotodiodePublisher(eprosima::fastdds::dds::DomainParticipant& participant,
                               const std::string& writer_profile = profile::photodiode_writer,
                               bool filter_for_readers = true);
  bool publish(const PhotodiodeData& sample);
  int matched_readers() const { return endpoint_.matched_readers(); }

 private:
  detail::WriterEndpoint endpoint_;
};

// Simulation only: true vehicle positions on "v2vlp/ground_truth".
struct GroundTruthData {
  std::uint32_t station_id = 0;
  double time_s = 0.0;
  double x_m = 0.0, y_m = 0.0;  // world ENU
  double heading_deg = 0.0;     // clockwise from north
};
class GroundTruthPublisher {
 public:
  explicit GroundTruthPublisher(eprosima::fastdds::dds::DomainParticipant& participant,
                                const std::string& writer_profile = profile::ground_truth_writer);
  bool publish(const GroundTruthData& truth);
  bool dispose(std::uint32_t station_id);  // the vehicle left the simulation
  int matched_readers() const { return endpoint_.matched_readers(); }

 private:
  detail::WriterEndpoint endpoint_;
};

// Who a station is, on "v2vlp/station_info" (the SUMO bridge publishes one per vehicle).
struct StationInfoData {
  std::uint32_t station_id = 0;
  std::string sumo_id, vehicle_type, vehicle_class;  // at most 128, 128, 64 characters
  double length_m = 0.0, width_m = 0.0;
};
class StationInfoPublisher {
 public:
  explicit StationInfoPublisher(eprosima::fastdds::dds::DomainParticipant& participant,
                                const std::string& writer_profile = profile::station_info_writer);
  // False when DDS refuses the sample; a name longer than its bound is refused without trying.
  bool publish(const StationInfoData& info);
  bool dispose(std::uint32_t station_id);  // the vehicle left
  int matched_readers() const { return endpoint_.matched_readers(); }

 private:
  detail::WriterEndpoint endpoint_;
};

}  // namespace v2vlp::participants
