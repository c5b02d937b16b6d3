#pragma once
// A content filter for v2vlp/photodiode that keeps the samples of one receiving station: each
// localization service subscribes to its own vehicle's photodiodes only.
//
// Why not the DDS-SQL filter ("rx_station_id = %0") that Fast DDS ships: in Fast DDS 2.9 it
// evaluates every sample through DynamicData, which throws and catches one std::invalid_argument
// per member (no @default annotation) -- with one filter per vehicle, most of a SUMO demo's time
// went into unwinding those exceptions. This filter reads the key from the serialized sample.
//
// Filter class kRxStationFilterClass, expression "rx_station_id = %0", one parameter: the station
// id (decimal). A writer whose participant has the class registered filters before sending
// (writer-side filtering); otherwise each reader filters what arrives.

#include <cstdint>
#include <optional>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}
namespace eprosima::fastrtps::rtps {
struct SerializedPayload_t;
}

namespace v2vlp::participants {

inline constexpr const char* kRxStationFilterClass = "V2VLP_RX_STATION";
inline constexpr const char* kRxStationFilterExpression = "rx_station_id = %0";

// Registers the filter class on the participant once (later calls find it). Throws
// std::runtime_error when Fast DDS refuses the registration.
void register_rx_station_filter(eprosima::fastdds::dds::DomainParticipant& participant);

// The rx_station_id of a serialized v2vlp::msg::PhotodiodeSample (CDR, little or big endian, or
// XCDR2 plain/delimited); nullopt for a payload too short or of another encapsulation.
std::optional<std::uint32_t> serialized_rx_station_id(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

}  // namespace v2vlp::participants
