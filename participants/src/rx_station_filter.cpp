#include "v2vlp/participants/rx_station_filter.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <stdexcept>
#include <string>

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::optional<std::uint32_t> serialized_rx_station_id(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  // RTPS serialized payload: a 2-byte representation identifier (big endian) and 2 option bytes,
  // then the sample. rx_station_id is PhotodiodeSample's first member (idl/v2vlp_types.idl): it
  // starts the body in CDR and plain XCDR2, and follows the 4-byte DHEADER in delimited XCDR2.
  if (payload.data == nullptr || payload.length < 8) return std::nullopt;
  const unsigned representation = (static_cast<unsigned>(payload.data[0]) << 8) | payload.data[1];
  std::size_t offset = 4;
  switch (representation) {
    case 0x0000: case 0x0001:  // CDR_BE, CDR_LE
    case 0x0006: case 0x0007:  // PLAIN_CDR2 BE, LE
      break;
    case 0x0008: case 0x0009:  // DELIMITED_CDR2 BE, LE
      offset = 8;
      break;
    default:  // parameter lists (mutable types): not how v2vlp types are written
      return std::nullopt;
  }
  if (payload.length < offset + 4) return std::nullopt;
  const unsigned char* p = payload.data + offset;
  const bool little = (representation & 1u) != 0;
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[little ? i : 3 - i]) << (8 * i);
  return v;
}

namespace {

class RxStationFilter final : public dds::IContentFilter {
 public:
  explicit RxStationFilter(std::uint32_t station) : station_(station) {}
  void set_station(std::uint32_t station) { station_ = station; }
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    const auto id = serialized_rx_station_id(payload);
    // A payload this filter cannot read passes: the reader's deserialization and the frame
    // matcher's receiver check (counted as wrong_receiver) decide about it.
    return !id || *id == station_;
  }

 private:
  std::uint32_t station_;
};

bool parse_station(const char* text, std::uint32_t& out) {
  if (text == nullptr || *text == '\0' || *text == '-' || *text == '+') return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (errno != 0 || *end != '\0' || v > 0xffffffffull) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

class RxStationFilterFactory final : public dds::IContentFilterFactory {
 public:
  ReturnCode create_content_filter(const char* /*filter_class_name*/, const char* type_name,
                                   const dds::TopicDataType* /*data_type*/, const char* filter_expression,
                                   const ParameterSeq& filter_parameters, dds::IContentFilter*& filter_instance) override {
    if (type_name == nullptr || std::strcmp(type_name, "v2vlp::msg::PhotodiodeSample") != 0)
      return ReturnCode::RETCODE_BAD_PARAMETER;
    // nullptr: only the parameters change (set_expression_parameters on an existing filter).
    if (filter_expression != nullptr && std::strcmp(filter_expression, kRxStationFilterExpression) != 0)
      return ReturnCode::RETCODE_BAD_PARAMETER;
    std::uint32_t station = 0;
    if (filter_parameters.length() != 1 || !parse_station(filter_parameters[0], station))
      return ReturnCode::RETCODE_BAD_PARAMETER;
    if (filter_instance != nullptr)
      static_cast<RxStationFilter*>(filter_instance)->set_station(station);
    else
      filter_instance = new RxStationFilter(station);
    return ReturnCode::RETCODE_OK;
  }
  ReturnCode delete_content_filter(const char* /*filter_class_name*/, dds::IContentFilter* filter_instance) override {
    delete static_cast<RxStationFilter*>(filter_instance);
    return ReturnCode::RETCODE_OK;
  }
};

}  // namespace

void register_rx_station_filter(dds::DomainParticipant& participant) {
  // Stateless, and a participant may outlive any object of ours: one factory for the process,
  // never destroyed.
  static RxStationFilterFactory* const factory = new RxStationFilterFactory();
  if (participant.lookup_content_filter_factory(kRxStationFilterClass) != nullptr) return;
  const ReturnCode rc = participant.register_content_filter_factory(kRxStationFilterClass, factory);
  // Two threads may race to register on one participant: the loser finds the winner's.
  if (rc != ReturnCode::RETCODE_OK && participant.lookup_content_filter_factory(kRxStationFilterClass) == nullptr)
    throw std::runtime_error(std::string("register content filter factory ") + kRxStationFilterClass);
}

}  // namespace v2vlp::participants
