#include "v2vlp/participants/topics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastcdr/exceptions/Exception.h>
#include <map>
#include <mutex>
#include <stdexcept>

#include "v2vlp/participants/rx_station_filter.hpp"
#include "v2vlp_typesPubSubTypes.h"
#include "v2vlp_typesTypeObject.h"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

namespace {
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<dds::DomainParticipant*, std::weak_ptr<Topics>>& registry() {
  static std::map<dds::DomainParticipant*, std::weak_ptr<Topics>> r;
  return r;
}

// The generated deserialize catches only NotEnoughMemoryException: a payload with an unexpected
// encapsulation kind throws BadParamException out of it, and so out of take_next_sample in a
// listener, ending the process on one malformed sample from any peer (found by
// fuzz/frame_matcher_fuzz). Here it is a failed deserialization, which Fast DDS drops.
template <class Generated>
class CheckedType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};
}  // namespace

void register_types() {
  static std::once_flag once;
  std::call_once(once, [] { registerv2vlp_typesTypes(); });
}

std::shared_ptr<Topics> Topics::attach(dds::DomainParticipant& participant) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  auto& slot = registry()[&participant];
  if (auto existing = slot.lock()) return existing;
  std::shared_ptr<Topics> created(new Topics(participant));
  slot = created;
  return created;
}

Topics::Topics(dds::DomainParticipant& participant) : participant_(participant) {
  // The local TypeObjects would serve Fast DDS's DDS-SQL content filter (v2vlp's own filter,
  // rx_station_filter.hpp, does not need them). They are not advertised in discovery: Fast DDS 2.9 would then touch its TypeObjectFactory on discovery threads, which
  // races with the rest of the process (see idl/strip_type_registration.cmake).
  register_types();
  std::pair<const char*, dds::TypeSupport> wanted[kTopicCount] = {
      {kBeaconTopic, dds::TypeSupport(new CheckedType<msg::BeaconPubSubType>())},
      {kPhotodiodeTopic, dds::TypeSupport(new CheckedType<msg::PhotodiodeSamplePubSubType>())},
      {kRelativePoseTopic, dds::TypeSupport(new CheckedType<msg::RelativePosePubSubType>())},
      {kGroundTruthTopic, dds::TypeSupport(new CheckedType<msg::GroundTruthPubSubType>())},
      {kStationInfoTopic, dds::TypeSupport(new CheckedType<msg::StationInfoPubSubType>())},
      {kAbsolutePoseTopic, dds::TypeSupport(new CheckedType<msg::AbsolutePosePubSubType>())},
  };
  try {
    for (int i = 0; i < kTopicCount; ++i) {
      const auto& [topic_name, type] = wanted[i];
      type->auto_fill_type_object(false);
      type->auto_fill_type_information(false);
      Entry& e = topics_[i];
      e.type_name = type.get_type_name();
      if (participant_.find_type(e.type_name).empty()) {
        if (type.register_type(&participant_) != ReturnCode_t::RETCODE_OK)
          throw std::runtime_error("register type " + e.type_name);
        e.registered_type = true;
      }
      if (auto* found = participant_.lookup_topicdescription(topic_name)) {
        e.topic = dynamic_cast<dds::Topic*>(found);
        if (!e.topic || found->get_type_name() != e.type_name)
          throw std::runtime_error(std::string("create topic ") + topic_name +
                                   ": the participant already has a topic description of that name with type " +
                                   found->get_type_name());
      } else {
        e.topic = participant_.create_topic(topic_name, e.type_name, dds::TOPIC_QOS_DEFAULT);
        if (!e.topic) throw std::runtime_error(std::string("create topic ") + topic_name);
        e.created_topic = true;
      }
    }
    // The receiver filter of the photodiode topic: readers (LocalizationService) use it, and
    // writers on this participant evaluate it before sending.
    if (!participant_.lookup_content_filter_factory(kRxStationFilterClass)) {
      register_rx_station_filter(participant_);
      registered_filter_ = true;
    }
  } catch (...) {
    release();
    throw;
  }
}

void Topics::release() noexcept {
  if (registered_filter_) participant_.unregister_content_filter_factory(kRxStationFilterClass);
  registered_filter_ = false;
  for (int i = kTopicCount - 1; i >= 0; --i) {
    Entry& e = topics_[i];
    if (e.created_topic && e.topic) participant_.delete_topic(e.topic);
    e.topic = nullptr;
    e.created_topic = false;
    if (e.registered_type) participant_.unregister_type(e.type_name);
    e.registered_type = false;
  }
}

Topics::~Topics() {
  release();
  std::lock_guard<std::mutex> lock(registry_mutex());
  auto it = registry().find(&participant_);
  if (it != registry().end() && it->second.expired()) registry().erase(it);
}

}  // namespace v2vlp::participants
