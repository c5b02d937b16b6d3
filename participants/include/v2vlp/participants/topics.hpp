#pragma once
// Registers the v2vlp types and finds or creates the v2vlp topics on a DomainParticipant that
// someone else owns. Every BeaconPublisher, LocalizationService, ... on one participant shares one
// Topics (reference counted): the topics exist once per participant, and what this helper
// created (types, topics) is deleted when the last user lets go. Topics and types the
// application created itself are found and left alone.

#include <memory>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace v2vlp::participants {

inline constexpr const char* kBeaconTopic = "v2vlp/beacon";
inline constexpr const char* kPhotodiodeTopic = "v2vlp/photodiode";
inline constexpr const char* kRelativePoseTopic = "v2vlp/relative_pose";
inline constexpr const char* kGroundTruthTopic = "v2vlp/ground_truth";
inline constexpr const char* kStationInfoTopic = "v2vlp/station_info";
inline constexpr const char* kAbsolutePoseTopic = "v2vlp/absolute_pose";

// Registers the v2vlp TypeObjects with Fast DDS once per process (thread-safe). Call it before
// creating a DomainParticipant that will carry v2vlp topics; Topics::attach calls it too.
void register_types();

class Topics {
 public:
  // The participant's shared Topics, created on first use. Throws std::runtime_error naming the
  // step that failed ("register type v2vlp::msg::Beacon", "create topic v2vlp/beacon").
  static std::shared_ptr<Topics> attach(eprosima::fastdds::dds::DomainParticipant& participant);

  eprosima::fastdds::dds::DomainParticipant& participant() const { return participant_; }
  eprosima::fastdds::dds::Topic& beacon() const { return *topics_[0].topic; }
  eprosima::fastdds::dds::Topic& photodiode() const { return *topics_[1].topic; }
  eprosima::fastdds::dds::Topic& relative_pose() const { return *topics_[2].topic; }
  eprosima::fastdds::dds::Topic& ground_truth() const { return *topics_[3].topic; }
  eprosima::fastdds::dds::Topic& station_info() const { return *topics_[4].topic; }
  eprosima::fastdds::dds::Topic& absolute_pose() const { return *topics_[5].topic; }

  ~Topics();
  Topics(const Topics&) = delete;
  Topics& operator=(const Topics&) = delete;

 private:
  explicit Topics(eprosima::fastdds::dds::DomainParticipant& participant);
  void release() noexcept;
  struct Entry {
    eprosima::fastdds::dds::Topic* topic = nullptr;
    bool created_topic = false;
    std::string type_name;
    bool registered_type = false;
  };
  eprosima::fastdds::dds::DomainParticipant& participant_;
  static constexpr int kTopicCount = 6;
  Entry topics_[kTopicCount];
  bool registered_filter_ = false;  // the rx station filter class (rx_station_filter.hpp)
};

}  // namespace v2vlp::participants
