#include "v2vlp/participants/subscribers.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "v2vlp/participants/topics.hpp"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

namespace {
template <class Msg> struct TopicOf;
template <> struct TopicOf<msg::RelativePose> {
  static dds::Topic& get(Topics& t) { return t.relative_pose(); }
  static constexpr const char* profile = profile::relative_pose_reader;
};
template <> struct TopicOf<msg::AbsolutePose> {
  static dds::Topic& get(Topics& t) { return t.absolute_pose(); }
  static constexpr const char* profile = profile::absolute_pose_reader;
};
template <> struct TopicOf<msg::Beacon> {
  static dds::Topic& get(Topics& t) { return t.beacon(); }
  static constexpr const char* profile = profile::beacon_reader;
};
template <> struct TopicOf<msg::PhotodiodeSample> {
  static dds::Topic& get(Topics& t) { return t.photodiode(); }
  static constexpr const char* profile = profile::photodiode_reader;
};
template <> struct TopicOf<msg::StationInfo> {
  static dds::Topic& get(Topics& t) { return t.station_info(); }
  static constexpr const char* profile = profile::station_info_reader;
};
template <> struct TopicOf<msg::GroundTruth> {
  static dds::Topic& get(Topics& t) { return t.ground_truth(); }
  static constexpr const char* profile = profile::ground_truth_reader;
};
}  // namespace

template <class Msg>
class Subscription<Msg>::Listener : public dds::DataReaderListener {
 public:
  explicit Listener(Subscription& owner) : owner_(owner) {}
  void on_data_available(dds::DataReader* reader) override {
    Msg sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        // A writer disposed the instance: a vehicle that left (its key is in `sample`).
        if (info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) ++owner_.disposed_;
        continue;
      }
      ++owner_.received_;
      if (owner_.callback_) owner_.callback_(sample);
    }
  }
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus&) override {
    ++owner_.incompatible_;
  }

 private:
  Subscription& owner_;
};

template <class Msg>
Subscription<Msg>::Subscription(dds::DomainParticipant& participant, Callback callback, const std::string& reader_profile)
    : topics_(Topics::attach(participant)), callback_(std::move(callback)), listener_(new Listener(*this)) {
  dds::Topic& topic = TopicOf<Msg>::get(*topics_);
  const std::string profile = reader_profile.empty() ? std::string(TopicOf<Msg>::profile) : reader_profile;
  const std::string what = "create data reader " + topic.get_name() + " (profile " + profile + ")";
  subscriber_ = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!subscriber_) throw std::runtime_error("create subscriber for " + topic.get_name());
  dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    participant.delete_subscriber(subscriber_);
    throw std::runtime_error(what + ": no such data_reader profile loaded (load the v2vlp QoS profiles first)");
  }
  reader_ = subscriber_->create_datareader(&topic, qos, listener_.get());
  if (!reader_) {
    participant.delete_subscriber(subscriber_);
    throw std::runtime_error(what);
  }
}

template <class Msg>
Subscription<Msg>::~Subscription() {
  // Detach the listener first so that no callback starts while the reader goes away.
  reader_->set_listener(nullptr);
  subscriber_->delete_datareader(reader_);
  topics_->participant().delete_subscriber(subscriber_);
}

template <class Msg>
int Subscription<Msg>::matched_writers() const {
  dds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

template class Subscription<msg::RelativePose>;
template class Subscription<msg::AbsolutePose>;
template class Subscription<msg::Beacon>;
template class Subscription<msg::PhotodiodeSample>;
template class Subscription<msg::GroundTruth>;
template class Subscription<msg::StationInfo>;

}  // namespace v2vlp::participants
