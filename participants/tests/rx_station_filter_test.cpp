// The receiver content filter: what it reads from serialized samples, and that services sharing a
// participant each receive only their own vehicle's photodiode samples over real Fast DDS.
#include <gtest/gtest.h>

#include <chrono>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <thread>

#include "rotation_scenario.hpp"
#include "test_domain.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/rx_station_filter.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp_typesPubSubTypes.h"

namespace rx_station_filter_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using namespace std::chrono_literals;

// As service_test.cpp: the domain is this test's index among all tests of the binary, so the two
// files' tests never share one.
constexpr int kBinaryOffset = 0;
constexpr auto kMatchTimeout = 10s;

msg::PhotodiodeSample sample(std::uint32_t rx) {
  msg::PhotodiodeSample s;
  s.rx_station_id(rx);
  s.detector_id(3);
  s.tx_station_id(9);
  s.led_id(1);
  s.time_s(12.5);
  s.rss_w(1e-6);
  return s;
}

SerializedPayload_t serialize_with(msg::PhotodiodeSample s, eprosima::fastcdr::Cdr::Endianness endianness) {
  msg::PhotodiodeSamplePubSubType type;
  SerializedPayload_t payload(type.m_typeSize);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.max_size);
  eprosima::fastcdr::Cdr cdr(buffer, endianness, eprosima::fastcdr::Cdr::DDS_CDR);
  payload.encapsulation = endianness == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
  cdr.serialize_encapsulation();
  s.serialize(cdr);
  payload.length = static_cast<std::uint32_t>(cdr.getSerializedDataLength());
  return payload;
}

TEST(RxStationFilter, ReadsTheReceiverFromWhatTheGeneratedTypeSerializes) {
  msg::PhotodiodeSamplePubSubType type;
  for (std::uint32_t rx : {0u, 1u, 258u, 0x12345678u, 0xffffffffu}) {
    msg::PhotodiodeSample s = sample(rx);
    SerializedPayload_t payload(type.m_typeSize);
    ASSERT_TRUE(type.serialize(&s, &payload));
    EXPECT_EQ(serialized_rx_station_id(payload), rx);
  }
}

TEST(RxStationFilter, ReadsBothByteOrders) {
  for (auto e : {eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS}) {
    const SerializedPayload_t payload = serialize_with(sample(0x01020304u), e);
    EXPECT_EQ(serialized_rx_station_id(payload), 0x01020304u) << "endianness " << static_cast<int>(e);
  }
}

TEST(RxStationFilter, LeavesShortAndParameterListPayloadsUndecided) {
  SerializedPayload_t payload = serialize_with(sample(5), eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  SerializedPayload_t short_payload(8);
  short_payload.length = 7;
  EXPECT_EQ(serialized_rx_station_id(short_payload), std::nullopt);
  payload.data[1] = 0x03;  // PL_CDR_LE: a mutable type's parameter list, not what v2vlp writes
  EXPECT_EQ(serialized_rx_station_id(payload), std::nullopt);
  SerializedPayload_t empty;
  EXPECT_EQ(serialized_rx_station_id(empty), std::nullopt);
}

class RxStationFilterDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { load_profiles(std::string(V2VLP_TEST_PROFILES)); }
  int domain() const { return test::test_domain_id(kBinaryOffset); }
};

using test::wait_until;

TEST_F(RxStationFilterDds, EachServiceOnASharedParticipantReceivesOnlyItsOwnVehiclesSamples) {
  OwnedParticipant vehicle_side(domain()), service_side(domain());
  PhotodiodePublisher samples(vehicle_side.get());
  const test::Scenario s = test::facing_pair();
  LocalizationServiceOptions options;
  options.log = [](const std::string&) {};  // samples without beacons are rejected: expected here
  LocalizationService one(service_side.get(), s.vehicles[0].config, options);
  LocalizationService two(service_side.get(), s.vehicles[1].config, options);
  ASSERT_EQ(s.vehicles[0].config.station_id, 1u);
  ASSERT_EQ(s.vehicles[1].config.station_id, 2u);
  ASSERT_TRUE(wait_until([&] { return samples.matched_readers() >= 2 && one.matched_photodiode_writers() >= 1 &&
                                      two.matched_photodiode_writers() >= 1; },
                         kMatchTimeout));
  // Interleaved, the last one for station 2: once both counts are complete, every sample for
  // the station without a service (7) has been through both filters too.
  constexpr int kFirst = 30, kSecond = 20;
  for (int i = 0; i < kFirst; ++i) {
    PhotodiodeData d{1, 0, 2, 0, 0.01 * i, 1e-6};
    samples.publish(d);
    d.rx_station_id = 7;
    samples.publish(d);
    if (i < kSecond) {
      d.rx_station_id = 2;
      d.tx_station_id = 1;
      samples.publish(d);
    }
    std::this_thread::sleep_for(1ms);  // a sensor's pace: best-effort readers keep bounded histories
  }
  PhotodiodeData last{2, 0, 1, 0, 1.0, 1e-6};
  samples.publish(last);
  ASSERT_TRUE(wait_until([&] { return one.stats().input.samples_received >= kFirst &&
                                      two.stats().input.samples_received >= kSecond + 1; },
                         kMatchTimeout))
      << one.stats().input.samples_received << " / " << two.stats().input.samples_received;
  EXPECT_EQ(one.stats().input.samples_received, static_cast<std::uint64_t>(kFirst));
  EXPECT_EQ(two.stats().input.samples_received, static_cast<std::uint64_t>(kSecond + 1));
  EXPECT_EQ(one.stats().input.count(RejectReason::wrong_receiver), 0u);
  EXPECT_EQ(two.stats().input.count(RejectReason::wrong_receiver), 0u);
}

TEST_F(RxStationFilterDds, RefusesAnotherExpressionOrAStationThatIsNoNumber) {
  OwnedParticipant p(domain());
  auto topics = Topics::attach(p.get());
  ASSERT_NE(p.get().lookup_content_filter_factory(kRxStationFilterClass), nullptr);
  for (const auto& [expression, parameter] : std::vector<std::pair<std::string, std::string>>{
           {"rx_station_id > %0", "1"}, {kRxStationFilterExpression, "one"}, {kRxStationFilterExpression, "-1"},
           {kRxStationFilterExpression, "4294967296"}, {kRxStationFilterExpression, ""}}) {
    dds::ContentFilteredTopic* t = p.get().create_contentfilteredtopic(
        "v2vlp/photodiode/bad", &topics->photodiode(), expression, {parameter}, kRxStationFilterClass);
    EXPECT_EQ(t, nullptr) << expression << " with " << parameter;
    if (t) p.get().delete_contentfilteredtopic(t);
  }
  dds::ContentFilteredTopic* good = p.get().create_contentfilteredtopic(
      "v2vlp/photodiode/good", &topics->photodiode(), kRxStationFilterExpression, {"4294967295"}, kRxStationFilterClass);
  EXPECT_NE(good, nullptr);
  if (good) p.get().delete_contentfilteredtopic(good);
  topics.reset();
  // What Topics registered, it removes with the last user.
  EXPECT_EQ(p.get().lookup_content_filter_factory(kRxStationFilterClass), nullptr);
}

}  // namespace
}  // namespace rx_station_filter_test
