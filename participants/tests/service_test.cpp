// The RAII services against real Fast DDS participants, in one process (one domain per test).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <thread>

#include "drive.hpp"
#include "fixed_lights_scene.hpp"
#include "rotation_scenario.hpp"
#include "test_domain.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp_typesPubSubTypes.h"

namespace service_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

// The in-process tests take domains 0..99 of this binary's range (tests/dds uses the next 100).
constexpr int kBinaryOffset = 0;
// Same bound as the estimator test: noiseless readings, exact headings.
constexpr double kPoseTolerance = 1e-6;
// The windowed estimator ("window", "snapshot") smooths the headings over its window by a
// quadratic, which rounds off this rig's abrupt turn starts: its poses are checked against their
// own covariance (position error within 3 standard deviations), not against the closed forms'.
constexpr double kWindowSigmas = 3.0;
// Discovery between two participants of one process (shared memory) takes well under a second;
// 10 s only bounds a failure.
constexpr auto kMatchTimeout = 10s;

// The relative-pose writer keeps the last 20 poses per neighbour (KEEP_LAST): a reader that falls
// behind loses older ones, never the newest 20 of an instance.
constexpr std::uint64_t kWriterHistory = 20;

// Waits until count() stops growing (100 ms without a new pose; bounded by kMatchTimeout).
template <class F>
void settle(F count) {
  std::size_t seen = count();
  test::wait_until([&] {
    std::this_thread::sleep_for(100ms);
    const std::size_t now = count();
    const bool still = now == seen;
    seen = now;
    return still;
  }, kMatchTimeout);
}

class ServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { load_profiles(std::string(V2VLP_TEST_PROFILES)); }
  int domain() const { return test::test_domain_id(kBinaryOffset); }
};

using test::wait_until;

TEST_F(ServiceTest, ServicesOnOneParticipantShareTheTopicsAndRemoveOnlyWhatTheyCreated) {
  OwnedParticipant p(domain());
  {
    BeaconPublisher beacons(p.get());
    LocalizationService a(p.get(), test::front_sensor_vehicle(1), {});
    LocalizationService b(p.get(), test::front_sensor_vehicle(2), {});
    EXPECT_NE(p.get().lookup_topicdescription(kBeaconTopic), nullptr);
    EXPECT_NE(p.get().lookup_topicdescription(kRelativePoseTopic), nullptr);
  }
  EXPECT_EQ(p.get().lookup_topicdescription(kBeaconTopic), nullptr);
  EXPECT_EQ(p.get().lookup_topicdescription(kPhotodiodeTopic), nullptr);
  EXPECT_TRUE(p.get().find_type("v2vlp::msg::Beacon").empty());
  EXPECT_TRUE(p.get().find_type("v2vlp::msg::RelativePose").empty());
}

TEST_F(ServiceTest, LeavesTheApplicationsOwnTopicAlone) {
  OwnedParticipant p(domain());
  dds::TypeSupport type(new msg::BeaconPubSubType());
  ASSERT_EQ(type.register_type(&p.get()), ReturnCode_t::RETCODE_OK);
  dds::Topic* own = p.get().create_topic(kBeaconTopic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(own, nullptr);
  { BeaconPublisher beacons(p.get()); }
  EXPECT_EQ(p.get().lookup_topicdescription(kBeaconTopic), own);
  EXPECT_FALSE(p.get().find_type(type.get_type_name()).empty());
  EXPECT_EQ(p.get().delete_topic(own), ReturnCode_t::RETCODE_OK);
}

TEST_F(ServiceTest, AConstructorThatFailsNamesTheStepAndLeavesNothingBehind) {
  OwnedParticipant p(domain());
  LocalizationServiceOptions o;
  o.relative_pose_writer_profile = "no_such_profile";
  try {
    LocalizationService s(p.get(), test::front_sensor_vehicle(1), o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create data writer v2vlp/relative_pose (profile no_such_profile)"),
              std::string::npos)
        << e.what();
  }
  try {
    BeaconPublisher b(p.get(), "nor_this_one");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create data writer v2vlp/beacon (profile nor_this_one)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(p.get().lookup_topicdescription(kBeaconTopic), nullptr);
  EXPECT_EQ(p.get().lookup_topicdescription(kRelativePoseTopic), nullptr);
  EXPECT_TRUE(p.get().find_type("v2vlp::msg::Beacon").empty());
}

TEST_F(ServiceTest, PublishesCorrectRelativePosesFromBeaconsAndSamplesOverDds) {
  // The vehicle's side (publishers, and a recorder) on one participant, the service on another.
  OwnedParticipant vehicle_side(domain()), service_side(domain());
  BeaconPublisher beacons(vehicle_side.get());
  PhotodiodePublisher samples(vehicle_side.get());
  std::mutex mutex;
  std::vector<msg::RelativePose> received;
  RelativePoseSubscription poses(vehicle_side.get(), [&](const msg::RelativePose& p) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(p);
  });
  test::Scenario s = test::facing_pair();
  s.duration_s = 3.0;  // vehicle 1 turns over [0.5, 2.5] s
  LocalizationService service(service_side.get(), s.vehicles[0].config, {});
  // Both ends of every link: a best-effort reader drops what arrives before it knows the writer.
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() >= 1 && samples.matched_readers() >= 1 &&
                                      service.matched_beacon_writers() >= 1 &&
                                      service.matched_photodiode_writers() >= 1 && poses.matched_writers() >= 1; },
                         kMatchTimeout));

  const auto bs = s.beacons();
  const auto ss = s.samples();
  std::size_t b = 0;
  for (const auto& x : ss) {
    while (b < bs.size() && bs[b].time_s <= x.time_s) beacons.publish(bs[b++]);
    samples.publish(x);
    // Best-effort readers keep a bounded history: pace the writes like a sensor would.
    std::this_thread::sleep_for(1ms);
  }
  // Bad input on the wire is counted, not fatal.
  PhotodiodeData bad = ss.back();
  bad.rx_station_id = 1;
  bad.time_s += 1.0;
  bad.rss_w = std::numeric_limits<double>::quiet_NaN();
  samples.publish(bad);
  ASSERT_TRUE(wait_until([&] { return service.stats().input.count(RejectReason::non_finite) == 1; }, kMatchTimeout));

  const ServiceStats st = service.stats();
  EXPECT_GT(st.poses_published, 50u) << "beacons " << st.input.beacons_accepted << " samples " << st.input.samples_received
                                     << " matched " << st.input.samples_matched << " rejected " << st.input.rejected_total()
                                     << " unpaired " << st.estimator.unpaired << " moved " << st.estimator.moved;
  // Only vehicle 1's samples reach its service (content filter on rx_station_id).
  EXPECT_EQ(st.input.count(RejectReason::wrong_receiver), 0u);
  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(mutex); return received.size() >= std::min<std::uint64_t>(st.poses_published, kWriterHistory); },
                         kMatchTimeout));
  settle([&] { std::lock_guard<std::mutex> l(mutex); return received.size(); });
  std::lock_guard<std::mutex> lock(mutex);
  int ok = 0;
  for (const auto& p : received) {
    EXPECT_EQ(p.ego_station_id(), 1u);
    EXPECT_EQ(p.neighbour_station_id(), 2u);
    if (p.status() != "ok") continue;
    const auto truth = s.truth(1, 2, p.time_s());
    if (p.method() == "window" || p.method() == "snapshot") {
      ASSERT_TRUE(p.covariance_available()) << p.method();
      EXPECT_LE((Eigen::Vector2d(p.x_forward_m(), p.y_left_m()) - truth.position_body).norm(),
                kWindowSigmas * std::sqrt(p.covariance()[0] + p.covariance()[3]))
          << p.method() << " t=" << p.time_s();
      continue;
    }
    ++ok;
    EXPECT_NEAR((Eigen::Vector2d(p.x_forward_m(), p.y_left_m()) - truth.position_body).norm(), 0.0, kPoseTolerance);
    EXPECT_NEAR(p.range_m(), truth.position_body.norm(), kPoseTolerance);
  }
  EXPECT_GT(ok, 0);
  if (received.size() == st.poses_published) {
    EXPECT_GT(ok, 50);  // none lost to the writer's history
  }
}

// With a light map, the service locates its own vehicle from the lights overhead and publishes
// "v2vlp/absolute_pose"; those samples do not reach the frame matcher.
TEST_F(ServiceTest, PublishesTheVehiclesOwnPositionFromTheFixedLightsOfItsMap) {
  OwnedParticipant vehicle_side(domain()), service_side(domain());
  PhotodiodePublisher samples(vehicle_side.get());
  std::mutex mutex;
  std::vector<msg::AbsolutePose> received;
  AbsolutePoseSubscription fixes(vehicle_side.get(), [&](const msg::AbsolutePose& p) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(p);
  });
  const auto lights = test::grid_of_lights();
  LocalizationServiceOptions options;
  options.fixed_lights = lights;
  options.estimators = {"two_sample"};  // this ego has a roof photodiode only: nothing for the window
  LocalizationService service(service_side.get(), test::ego_with_roof(), options);
  ASSERT_TRUE(wait_until([&] { return samples.matched_readers() >= 1 && service.matched_photodiode_writers() >= 1 &&
                                      fixes.matched_writers() >= 1; },
                         kMatchTimeout));
  // Driving diagonally across the bay at 5 m/s, 100 readings per second.
  constexpr int kInstants = 60;
  auto where = [](int k) { return Eigen::Vector2d(1.0 + 0.05 * k, 2.0 + 0.05 * k); };
  for (int k = 0; k < kInstants; ++k) {
    for (const auto& r : test::readings_at(where(k), 0.01 * k, lights)) samples.publish(r);
    std::this_thread::sleep_for(5ms);  // paced like a sensor, for the best-effort reader's history
  }
  // The last instant stays open until a later reading closes it: the newest fix is the
  // second-last instant's. The writer keeps the last 20 per vehicle (KEEP_LAST, as the relative
  // poses): a reader that falls behind loses older ones, never the newest 20.
  const double newest = 0.01 * (kInstants - 2);
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> l(mutex);
    return !received.empty() && std::abs(received.back().time_s() - newest) < 1e-9;
  }, kMatchTimeout)) << "fixes published " << service.stats().absolute_poses_published;
  const ServiceStats st = service.stats();
  EXPECT_EQ(st.fixed_lights.fixes, static_cast<std::uint64_t>(kInstants - 1));
  EXPECT_EQ(st.absolute_poses_published, static_cast<std::uint64_t>(kInstants - 1));
  EXPECT_EQ(st.input.samples_received, 0u) << "light samples are not the frame matcher's";
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_GE(received.size(), kWriterHistory);
  for (const auto& p : received) {
    EXPECT_EQ(p.station_id(), test::kEgo);
    EXPECT_EQ(std::string(p.method()), "fixed_lights");
    EXPECT_EQ(std::string(p.status()), "ok");
    EXPECT_TRUE(p.covariance_available());
    const int k = static_cast<int>(std::lround(p.time_s() / 0.01));
    EXPECT_LT((Eigen::Vector2d(p.east_m(), p.north_m()) - where(k)).norm(), kPoseTolerance) << "instant " << k;
  }
}

// A spoofer on its own participant publishes the beacons of the car ahead (whose own do not reach
// the ego), claiming a heading 30 deg off, while that car's light carries its id to the ego's
// multi-face receiver; a car in the next lane is honest. Without the detector the estimators
// publish poses built on the lie (the light fits, pulled by the heading prior); the service must
// publish none of the spoofed id, keep publishing the honest car's, and count.
TEST_F(ServiceTest, PublishesNoPoseOfANeighbourWhoseSpoofedBeaconsContradictItsLightAndCountsIt) {
  constexpr std::uint32_t kSpoofed = 2, kHonest = 3;
  // 3.5 s of driving: the lie is flagged after 2 s of inconsistent fits (persistence_s).
  constexpr double kDuration = 3.5;
  OwnedParticipant vehicle_side(domain()), spoofer_side(domain()), service_side(domain());
  BeaconPublisher beacons(vehicle_side.get());
  PhotodiodePublisher samples(vehicle_side.get());
  BeaconPublisher forged(spoofer_side.get());
  std::mutex mutex;
  std::vector<msg::RelativePose> received;
  RelativePoseSubscription poses(vehicle_side.get(), [&](const msg::RelativePose& p) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(p);
  });
  Rng rng(21);
  auto [ego, leader] = test::random_pair(rng, /*multiface=*/true);
  const double ahead = Pose2{ego.motion.p0, ego.motion.yaw0}.to_body(leader.motion.p0).x();
  const test::Vehicle honest = test::next_lane(ego, kHonest, ahead + 2.0);
  // The sensors as the bridge simulates them (night, 0.5 deg compasses, the odometry).
  const ShotThermalParams receiver = WindowPoseEstimatorOptions::default_receiver_noise();
  const OdometryNoise odometry(0.02, 150e-6 * 9.80665);
  test::DriveNoise noise;
  noise.receiver = &receiver;
  noise.compass_white = noise.compass_bias_sigma = deg_to_rad(0.5);
  noise.odometry = &odometry;
  noise.declared_disp_std_m = odometry.odometry_sigma_m(noise.beacon_period_s);
  const auto events = test::drive_events(ego, {leader, honest}, kDuration, noise, &rng);

  LocalizationService service(service_side.get(), ego.config, {});
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() >= 1 && forged.matched_readers() >= 1 &&
                                      samples.matched_readers() >= 1 && service.matched_beacon_writers() >= 2 &&
                                      service.matched_photodiode_writers() >= 1 && poses.matched_writers() >= 1; },
                         kMatchTimeout));
  std::uint64_t published = 0;
  for (const auto& e : events) {
    if (!e.beacon) {
      samples.publish(e.p);
      ++published;
      std::this_thread::sleep_for(1ms);  // paced like a sensor, for the best-effort reader's history
    } else if (e.b.station_id == kSpoofed) {
      BeaconData lie = e.b;
      lie.heading_deg = wrap_360(lie.heading_deg + 30.0);
      forged.publish(lie);
    } else {
      beacons.publish(e.b);
    }
  }
  // Best effort may lose a few samples: done when the service has seen nearly all and no more come.
  std::uint64_t seen = 0;
  ASSERT_TRUE(wait_until([&] {
    const std::uint64_t now = service.stats().input.samples_received;
    const bool settled = now == seen && now >= published * 9 / 10;
    seen = now;
    if (!settled) std::this_thread::sleep_for(100ms);
    return settled;
  }, kMatchTimeout)) << seen << " of " << published << " samples";
  const ServiceStats st = service.stats();
  EXPECT_GE(st.misbehaviour.flagged, 1u);
  EXPECT_GT(st.misbehaviour.heading_disagreements, 0u);
  EXPECT_GT(st.misbehaviour.poses_withheld, 0u);
  EXPECT_EQ(st.misbehaviour.heading_jumps + st.misbehaviour.speed_jumps + st.misbehaviour.sideways, 0u)
      << "the lie is steady: only the light shows it";
  ASSERT_TRUE(wait_until([&] { std::lock_guard<std::mutex> l(mutex); return received.size() >= std::min<std::uint64_t>(st.poses_published, kWriterHistory); },
                         kMatchTimeout));
  settle([&] { std::lock_guard<std::mutex> l(mutex); return received.size(); });
  std::lock_guard<std::mutex> lock(mutex);
  int spoofed = 0, honest_ok = 0;
  for (const auto& p : received) {
    if (p.neighbour_station_id() == kSpoofed) ++spoofed;
    if (p.neighbour_station_id() == kHonest && p.status() == "ok") ++honest_ok;
  }
  EXPECT_EQ(spoofed, 0) << "poses of the spoofed neighbour published";
  // 3.5 s at 10 Hz, a window and a snapshot pose each: ~70; half of them asserted (when the
  // reader lost none to the writer's history).
  EXPECT_GT(honest_ok, 0);
  if (received.size() == st.poses_published) {
    EXPECT_GT(honest_ok, 35);
  }
}

// A vehicle that leaves: its beacon instance is disposed, and a reader sees that at once.
TEST_F(ServiceTest, ADisposedBeaconInstanceReachesTheReaders) {
  OwnedParticipant writer_side(domain()), reader_side(domain());
  BeaconSubscription reader(reader_side.get(), {});
  BeaconPublisher beacons(writer_side.get());
  ASSERT_TRUE(wait_until([&] { return beacons.matched_readers() == 1 && reader.matched_writers() == 1; }, kMatchTimeout));
  BeaconData b;
  b.station_id = 7;
  b.time_s = 1.0;
  ASSERT_TRUE(beacons.publish(b));
  ASSERT_TRUE(wait_until([&] { return reader.received() == 1; }, kMatchTimeout));
  ASSERT_TRUE(beacons.dispose(7));
  EXPECT_TRUE(wait_until([&] { return reader.disposed() == 1; }, kMatchTimeout));
  EXPECT_EQ(reader.received(), 1u);  // a dispose is no beacon
}

// Found by fuzz/frame_matcher_fuzz: the generated type support let fastcdr's BadParamException
// (a payload whose encapsulation kind is not CDR) escape from deserialize, i.e. from
// take_next_sample inside a listener: one malformed sample from any peer ended the process.
TEST_F(ServiceTest, AMalformedPayloadFailsToDeserializeInsteadOfThrowing) {
  OwnedParticipant p(domain());
  const auto topics = Topics::attach(p.get());
  dds::TypeSupport type = p.get().find_type("v2vlp::msg::Beacon");
  ASSERT_FALSE(type.empty());
  msg::Beacon sent;
  sent.station_id(7);
  sent.heading_deg(12.5);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type->m_typeSize);
  ASSERT_TRUE(type->serialize(&sent, &payload));
  msg::Beacon received;
  ASSERT_TRUE(type->deserialize(&payload, &received));
  EXPECT_EQ(received.station_id(), 7u);
  EXPECT_EQ(received.heading_deg(), 12.5);

  payload.data[1] = 0x04;  // encapsulation kind 4: not a CDR kind fastcdr knows
  bool ok = true;
  EXPECT_NO_THROW(ok = type->deserialize(&payload, &received));
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace service_test
