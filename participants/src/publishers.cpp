#include "v2vlp/participants/publishers.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "v2vlp/participants/topics.hpp"
#include "v2vlp/participants/wire.hpp"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

namespace detail {

WriterEndpoint::WriterEndpoint(dds::DomainParticipant& participant, Kind kind, const std::string& profile,
                               bool filter_for_readers)
    : topics_(Topics::attach(participant)) {
  dds::Topic* topic = nullptr;
  switch (kind) {
    case Kind::beacon: topic = &topics_->beacon(); break;
    case Kind::photodiode: topic = &topics_->photodiode(); break;
    case Kind::relative_pose: topic = &topics_->relative_pose(); break;
    case Kind::absolute_pose: topic = &topics_->absolute_pose(); break;
    case Kind::ground_truth: topic = &topics_->ground_truth(); break;
    case Kind::station_info: topic = &topics_->station_info(); break;
  }
  const std::string what = "create data writer " + topic->get_name() + " (profile " + profile + ")";
  publisher_ = participant.create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  if (!publisher_) throw std::runtime_error("create publisher for " + topic->get_name());
  dds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    participant.delete_publisher(publisher_);
    throw std::runtime_error(what + ": no such data_writer profile loaded (load the v2vlp QoS profiles first)");
  }
  if (!filter_for_readers) qos.writer_resource_limits().reader_filters_allocation.maximum = 0;
  writer_ = publisher_->create_datawriter(topic, qos);
  if (!writer_) {
    participant.delete_publisher(publisher_);
    throw std::runtime_error(what);
  }
}

WriterEndpoint::~WriterEndpoint() {
  publisher_->delete_datawriter(writer_);
  topics_->participant().delete_publisher(publisher_);
}

int WriterEndpoint::matched_readers() const {
  dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace detail

BeaconPublisher::BeaconPublisher(dds::DomainParticipant& participant, const std::string& writer_profile)
    : endpoint_(participant, detail::WriterEndpoint::Kind::beacon, writer_profile) {}

bool BeaconPublisher::publish(const BeaconData& beacon) {
  msg::Beacon m = to_msg(beacon);
  return endpoint_.writer().write(&m);
}

bool BeaconPublisher::dispose(std::uint32_t station_id) {
  msg::Beacon key;
  key.station_id(station_id);
  return endpoint_.writer().dispose(&key, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) == ReturnCode_t::RETCODE_OK;
}

PhotodiodePublisher::PhotodiodePublisher(dds::DomainParticipant& participant, const std::string& writer_profile,
                                         bool filter_for_readers)
    : endpoint_(participant, detail::WriterEndpoint::Kind::photodiode, writer_profile, filter_for_readers) {}

bool PhotodiodePublisher::publish(const PhotodiodeData& sample) {
  msg::PhotodiodeSample m = to_msg(sample);
  return endpoint_.writer().write(&m);
}

GroundTruthPublisher::GroundTruthPublisher(dds::DomainParticipant& participant, const std::string& writer_profile)
    : endpoint_(participant, detail::WriterEndpoint::Kind::ground_truth, writer_profile) {}

bool GroundTruthPublisher::publish(const GroundTruthData& t) {
  msg::GroundTruth m = to_msg(t);
  return endpoint_.writer().write(&m);
}

bool GroundTruthPublisher::dispose(std::uint32_t station_id) {
  msg::GroundTruth key;
  key.station_id(station_id);
  return endpoint_.writer().dispose(&key, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) == ReturnCode_t::RETCODE_OK;
}

StationInfoPublisher::StationInfoPublisher(dds::DomainParticipant& participant, const std::string& writer_profile)
    : endpoint_(participant, detail::WriterEndpoint::Kind::station_info, writer_profile) {}

bool StationInfoPublisher::publish(const StationInfoData& info) {
  // The IDL bounds: a longer string would fail in serialization, inside Fast DDS.
  if (info.sumo_id.size() > 128 || info.vehicle_type.size() > 128 || info.vehicle_class.size() > 64) return false;
  msg::StationInfo m = to_msg(info);
  return endpoint_.writer().write(&m);
}

bool StationInfoPublisher::dispose(std::uint32_t station_id) {
  msg::StationInfo key;
  key.station_id(station_id);
  return endpoint_.writer().dispose(&key, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) == ReturnCode_t::RETCODE_OK;
}

}  // namespace v2vlp::participants
