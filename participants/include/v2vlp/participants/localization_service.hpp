#pragma once
// The localization service an in-vehicle application attaches to its own DomainParticipant:
// subscribes to every station's beacons (the neighbours' and this vehicle's own, for its heading)
// and to this vehicle's photodiode samples, matches them (FrameMatcher), feeds the estimator
// (PoseEstimator; by default the two-sample solvers and the windowed estimator side by side) and
// publishes "v2vlp/relative_pose". Neighbours whose beacons contradict physics or their own light
// are flagged and excluded (MisbehaviourDetector): none of their poses is published. Given a map of fixed lights (tunnel, garage, street lights)
// and a vehicle with a roof photodiode, it also locates the vehicle itself from the lights it
// sees (FixedLightTracker) and publishes "v2vlp/absolute_pose".
//
//   auto* participant = DomainParticipantFactory::get_instance()->create_participant(...);  // the app's
//   v2vlp::participants::load_profiles();                     // the v2vlp QoS profiles
//   v2vlp::participants::LocalizationService service(*participant, my_vehicle_config);
//   ...                                                       // runs on DDS's threads
//
// A neighbour's pose stream ends when its vehicle leaves (its writer disposes its beacon
// instance, or the instance loses its last writer), when its beacons stop (none for the
// matcher's history_s of the ego's own beacon time: FrameMatcherOptions), or when its clock
// restarts (a jump back by more than history_s; the ego's restart ends every stream). Then the
// service disposes its "v2vlp/relative_pose" instance, so that readers drop its last pose at
// once, and the estimators forget it: no pose of it is published until its samples match again,
// as a fresh neighbour's.
//
// RAII: the constructor throws std::runtime_error naming the step that failed (and
// std::invalid_argument on invalid options or configuration); the destructor deletes exactly
// the entities the constructor created. Bad input never throws: it is counted (stats()).

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "v2vlp/participants/beacon_station_filter.hpp"
#include "v2vlp/participants/estimator.hpp"
#include "v2vlp/participants/fixed_light_tracker.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/misbehaviour.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class ContentFilteredTopic;
class DataReader;
class Subscriber;
}  // namespace eprosima::fastdds::dds
namespace eprosima::fastrtps::rtps {
struct InstanceHandle_t;
}

namespace v2vlp::participants {

struct LocalizationServiceOptions {
  FrameMatcherOptions matcher;
  TwoSampleEstimatorOptions two_sample;
  WindowPoseEstimatorOptions window;
  // The estimators behind the service, by name: "two_sample" (TwoSampleEstimator with
  // `two_sample`) and "window" (WindowPoseEstimator with `window`: the "window" and "snapshot"
  // methods). Each sample goes to all of them; their poses are published side by side.
  std::vector<std::string> estimators = {"two_sample", "window"};
  // A custom estimator instead of `estimators`, when set (the misbehaviour detector then judges
  // the beacons' kinematics only: it sees no window fits).
  std::function<std::unique_ptr<PoseEstimator>()> make_estimator;
  // Which neighbours are excluded, and for how long (enabled = false: none). The detector sees
  // every beacon the matcher accepted and every fit of the "window" estimator (through
  // window.on_fit, before any on_fit of the application's, which is still called).
  MisbehaviourOptions misbehaviour;
  std::string beacon_reader_profile = profile::beacon_reader;
  std::string photodiode_reader_profile = profile::photodiode_reader;
  std::string relative_pose_writer_profile = profile::relative_pose_writer;
  // Fixed lights with known positions: their samples (tx_station_id a light's id) go to a
  // FixedLightTracker when the vehicle has a roof detector, not to the frame matcher. Empty: off.
  std::vector<FixedLight> fixed_lights;
  FixedLightTrackerOptions fixed_light;
  std::string absolute_pose_writer_profile = profile::absolute_pose_writer;
  // Subscribe to this vehicle's photodiode samples only, through a content filter
  // ("rx_station_id = <ego>", rx_station_filter.hpp), so that other vehicles' samples need not
  // reach this reader.
  bool filter_by_receiver = true;
  // Take the beacons of this vehicle and of the neighbours whose light it saw within
  // beacon_filter.keep_s only (BeaconStationFilter): among many vehicles, the others' beacons
  // are most of a service's input and all of no use. false: every station's beacons.
  bool filter_beacons_by_light = true;
  BeaconStationFilterOptions beacon_filter;
  LogSink log = stderr_log_sink();
};

struct ServiceStats {
  InputStats input;
  EstimatorStats estimator;
  std::uint64_t poses_published = 0;
  std::uint64_t publish_failures = 0;
  FixedLightStats fixed_lights;           // zero without a light map
  std::uint64_t absolute_poses_published = 0;
  MisbehaviourStats misbehaviour;
  // Neighbours whose beacon instance was disposed or lost its writers (input.neighbours_expired:
  // those whose beacons stopped; input.time_resets: restarted clocks).
  std::uint64_t neighbours_left = 0;
  // Relative-pose instances disposed because their neighbour's stream ended.
  std::uint64_t pose_instances_disposed = 0;
};

class LocalizationService {
 public:
  LocalizationService(eprosima::fastdds::dds::DomainParticipant& participant, const VehicleConfig& ego,
                      LocalizationServiceOptions options = {});
  ~LocalizationService();
  LocalizationService(const LocalizationService&) = delete;
  LocalizationService& operator=(const LocalizationService&) = delete;

  std::uint32_t station_id() const { return station_id_; }
  // Writers this service's readers have matched (diagnostics; tests wait for them).
  int matched_beacon_writers() const;
  int matched_photodiode_writers() const;
  // A consistent snapshot of the counters.
  ServiceStats stats() const;

 private:
  class Listener;
  void handle_beacon(const BeaconData& beacon);
  void handle_sample(const PhotodiodeData& sample);
  // The writer disposed a beacon instance, or its last writer went.
  void handle_beacon_end(const eprosima::fastrtps::rtps::InstanceHandle_t& instance);
  void end_streams();  // of the stations the matcher dropped
  void dispose_pose(std::uint32_t neighbour);
  void publish(const std::vector<MatchedSample>& matched);
  void publish(const AbsolutePoseEstimate& fix);
  void release() noexcept;

  std::uint32_t station_id_;
  LogSink log_;
  mutable std::mutex mutex_;  // the readers' listeners run on DDS threads
  FrameMatcher matcher_;
  MisbehaviourDetector misbehaviour_;  // before estimator_, whose on_fit reports to it
  std::unique_ptr<PoseEstimator> estimator_;
  std::unique_ptr<FixedLightTracker> lights_;  // with a light map and a roof detector
  ServiceStats counters_;
  std::set<std::uint32_t> pose_instances_;  // neighbours whose pose instance is alive

  std::shared_ptr<Topics> topics_;
  eprosima::fastdds::dds::DomainParticipant& participant_;
  std::unique_ptr<detail::WriterEndpoint> pose_writer_, absolute_writer_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_ = nullptr;
  std::unique_ptr<BeaconStationFilter> beacon_filter_;  // outlives beacon_filtered_
  eprosima::fastdds::dds::ContentFilteredTopic* beacon_filtered_ = nullptr;
  std::unique_ptr<Listener> beacon_listener_, sample_listener_;
  eprosima::fastdds::dds::DataReader* beacon_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* sample_reader_ = nullptr;
};

}  // namespace v2vlp::participants
