#pragma once
// A callback subscription to one of the v2vlp topics on an application's participant (the
// recorder, evaluation tools). RAII like the publishers: the constructor throws
// std::runtime_error naming the failed step, the destructor deletes what it created. The
// callback runs on a DDS thread, one sample at a time.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "v2vlp_types.h"
#include "v2vlp/participants/profiles.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DataReader;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace v2vlp::participants {

class Topics;

template <class Msg>
class Subscription {
 public:
  using Callback = std::function<void(const Msg&)>;
  // profile: the data_reader profile; empty: the topic's default v2vlp reader profile.
  Subscription(eprosima::fastdds::dds::DomainParticipant& participant, Callback callback,
               const std::string& reader_profile = {});
  ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  int matched_writers() const;
  // Writers discovered whose QoS does not match this reader's (they deliver nothing).
  int incompatible_qos_events() const { return incompatible_.load(); }
  std::uint64_t received() const { return received_.load(); }
  // Instances the writers disposed (vehicles that left the road or the simulation).
  std::uint64_t disposed() const { return disposed_.load(); }

 private:
  class Listener;
  std::shared_ptr<Topics> topics_;
  Callback callback_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int> incompatible_{0};
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> disposed_{0};
};

using RelativePoseSubscription = Subscription<msg::RelativePose>;
using AbsolutePoseSubscription = Subscription<msg::AbsolutePose>;
using BeaconSubscription = Subscription<msg::Beacon>;
using PhotodiodeSubscription = Subscription<msg::PhotodiodeSample>;
using GroundTruthSubscription = Subscription<msg::GroundTruth>;
using StationInfoSubscription = Subscription<msg::StationInfo>;

}  // namespace v2vlp::participants
