// BeaconStationFilter: a localization service takes the beacons of its own vehicle and of the
// neighbours whose light it saw lately, and no others (real Fast DDS participants).
#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <stdexcept>
#include <thread>

#include "rotation_scenario.hpp"
#include "test_domain.hpp"
#include "v2vlp/participants/beacon_station_filter.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"

namespace beacon_station_filter_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
using namespace std::chrono_literals;

constexpr int kBinaryOffset = 0;  // the range of service_test.cpp: one index per test of this binary
constexpr auto kMatchTimeout = 10s;

class BeaconStationFilterTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { load_profiles(std::string(V2VLP_TEST_PROFILES)); }
  int domain() const { return test::test_domain_id(kBinaryOffset); }
};

using test::wait_until;

TEST_F(BeaconStationFilterTest, PassesTheEgoAlwaysANeighbourInSightUntilKeepSecondsOfSampleTimeWithoutIt) {
  OwnedParticipant p(domain());
  BeaconStationFilterOptions options;
  options.keep_s = 2.0;
  BeaconStationFilter filter(p.get(), 1, options);
  EXPECT_TRUE(filter.passes(1));
  EXPECT_FALSE(filter.passes(2));
  filter.saw(2, 10.0);
  EXPECT_TRUE(filter.passes(2));
  filter.saw(3, 11.5);
  EXPECT_TRUE(filter.passes(2));  // 1.5 s since its light: kept
  filter.saw(3, 12.6);
  EXPECT_FALSE(filter.passes(2));  // 2.6 s: out of sight
  EXPECT_TRUE(filter.passes(3));
  EXPECT_NE(p.get().lookup_content_filter_factory(filter.class_name().c_str()), nullptr);
}

TEST_F(BeaconStationFilterTest, RefusesAKeepThatIsNotPositive) {
  OwnedParticipant p(domain());
  BeaconStationFilterOptions options;
  options.keep_s = 0.0;
  EXPECT_THROW(BeaconStationFilter(p.get(), 1, options), std::invalid_argument);
}

TEST_F(BeaconStationFilterTest, AServiceReceivesTheBeaconsOfItselfAndOfTheNeighboursItSeesOnly) {
  OwnedParticipant vehicle_side(domain()), service_side(domain());
  BeaconPublisher beacons(vehicle_side.get());
  PhotodiodePublisher samples(vehicle_side.get());
  const test::Scenario s = test::facing_pair();
  LocalizationServiceOptions options;
  options.log = [](const std::string&) {};  // samples without a full bracket are rejected: expected here
  LocalizationService service(service_side.get(), s.vehicles[0].config, options);
  ASSERT_EQ(service.station_id(), 1u);
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() >= 1 && samples.matched_readers() >= 1 &&
                                      service.matched_beacon_writers() >= 1 &&
                                      service.matched_photodiode_writers() >= 1; },
                         kMatchTimeout));
  auto beacon = [](std::uint32_t station, double t) {
    BeaconData b;
    b.station_id = station;
    b.time_s = t;
    return b;
  };
  // Before any light: station 1's (the ego's) beacons only.
  for (int i = 0; i < 5; ++i) {
    for (std::uint32_t station : {1u, 2u, 3u}) beacons.publish(beacon(station, 0.05 * i));
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(wait_until([&] { return service.stats().input.beacons_received >= 5; }, kMatchTimeout));
  // Station 2's light: its later beacons pass too; station 3 stays out.
  samples.publish(PhotodiodeData{1, 0, 2, 0, 0.25, 1e-6});
  ASSERT_TRUE(wait_until([&] { return service.stats().input.samples_received >= 1; }, kMatchTimeout));
  for (int i = 5; i < 10; ++i) {
    for (std::uint32_t station : {3u, 2u, 1u}) beacons.publish(beacon(station, 0.05 * i));
    std::this_thread::sleep_for(1ms);
  }
  // The last beacon of each round is the ego's: once 15 have arrived, every one of station 3 has
  // been through the filter as well.
  ASSERT_TRUE(wait_until([&] { return service.stats().input.beacons_received >= 15; }, kMatchTimeout))
      << service.stats().input.beacons_received;
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(service.stats().input.beacons_received, 15u);
}

TEST_F(BeaconStationFilterTest, WithoutTheFilterAServiceReceivesEveryStationsBeacons) {
  OwnedParticipant vehicle_side(domain()), service_side(domain());
  BeaconPublisher beacons(vehicle_side.get());
  const test::Scenario s = test::facing_pair();
  LocalizationServiceOptions options;
  options.filter_beacons_by_light = false;
  options.log = [](const std::string&) {};
  LocalizationService service(service_side.get(), s.vehicles[0].config, options);
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() >= 1 && service.matched_beacon_writers() >= 1; },
                         kMatchTimeout));
  for (int i = 0; i < 5; ++i) {
    for (std::uint32_t station : {3u, 2u, 1u}) {
      BeaconData b;
      b.station_id = station;
      b.time_s = 0.05 * i;
      beacons.publish(b);
    }
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(wait_until([&] { return service.stats().input.beacons_received >= 15; }, kMatchTimeout))
      << service.stats().input.beacons_received;
}

}  // namespace
}  // namespace beacon_station_filter_test
