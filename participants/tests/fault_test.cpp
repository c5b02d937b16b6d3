// Faults of the DDS streams, end to end through real Fast DDS participants: a vehicle side
// publishes crafted beacon and photodiode streams built from the forward model (known true
// poses) to a LocalizationService on its own participant, and a raw DataReader on
// "v2vlp/relative_pose" sees what the service makes of them: duplicated, reordered and late
// samples, a neighbour whose beacons stop or whose vehicle leaves, and a source clock that jumps
// back.
//
// The streams go RELIABLE here (fault_test_profiles.xml), so that each crafted fault reaches the
// service exactly as written and its counters compare exactly with the same stream through the
// service's pipeline without DDS (drive.hpp's feed: the matcher, the detector, the estimators).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "drive.hpp"
#include "test_domain.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp_typesPubSubTypes.h"

namespace fault_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

// This binary's domains (service_test.cpp's range: the test's index among all of the binary's).
constexpr int kBinaryOffset = 0;
constexpr auto kMatchTimeout = 10s;
// Delivery of a few thousand reliable samples and the service's fits; only bounds a failure.
constexpr auto kDeliveryTimeout = 60s;
constexpr std::uint32_t kEgo = 1, kLeader = 2, kNextLane = 3;
constexpr const char* kReliableWriter = "v2vlp_test_reliable_writer";
constexpr const char* kReliableReader = "v2vlp_test_reliable_reader";
// Noiseless readings and exact compasses: every published pose (two-sample and windowed) is the
// true one to the solvers' convergence and the odometry's interpolation between beacons (at most
// 1.4e-5 m in these drives); 1 mm leaves a wide margin and is still far below any fault's effect
// (a reading matched to the wrong beacons, a window across a restarted clock: metres).
constexpr double kPositionTolerance = 1e-3;
// Pose counts through DDS against the same stream without DDS: the service sees the samples in
// the order written, so the same poses come out (equal in every run so far); 2 % allows for a
// burst the reader takes instance by instance (links out of time order across one instant),
// which costs the window estimator a reading or two.
constexpr double kCountTolerance = 0.02;

// Source time of the drives: far from zero, so that a clock that jumps back by 1000 s stays >= 0.
constexpr double kEpoch = 1000.0;

struct Drive {
  test::Vehicle ego;
  std::vector<test::Vehicle> neighbours;
  std::vector<test::DriveEvent> events;  // source times from kEpoch
};

// The ego behind a leader with a car in the next lane (issue 6's multi-face receiver behind two
// tail lights each), noiseless.
Drive make_drive(double duration_s) {
  Rng rng(5);
  auto [ego, leader] = test::random_pair(rng, /*multiface=*/true);
  const double ahead = Pose2{ego.motion.p0, ego.motion.yaw0}.to_body(leader.motion.p0).x();
  Drive d{ego, {leader, test::next_lane(ego, kNextLane, ahead + 2.0)}, {}};
  d.events = test::drive_events(d.ego, d.neighbours, duration_s);
  for (auto& e : d.events) {
    e.t += kEpoch;
    e.b.time_s += kEpoch;
    e.p.time_s += kEpoch;
  }
  return d;
}

// The service's pipeline (default options) over the events, without DDS.
test::Stream without_dds(const Drive& d, const std::vector<test::DriveEvent>& events) {
  MisbehaviourDetector detector(kEgo, {});
  std::vector<std::unique_ptr<PoseEstimator>> list;
  list.push_back(std::make_unique<TwoSampleEstimator>());
  list.push_back(std::make_unique<WindowPoseEstimator>(d.ego.config, test::with_detector({}, detector)));
  CompositeEstimator estimator(std::move(list));
  return test::feed(d.ego.config, events, estimator, &detector);
}

const test::Vehicle& neighbour(const Drive& d, std::uint32_t id) {
  for (const auto& n : d.neighbours)
    if (n.config.station_id == id) return n;
  throw std::invalid_argument("no such neighbour");
}

// A raw reader of "v2vlp/relative_pose" (the shipped reader profile): every valid pose, and the
// instances it saw disposed (their keys), in the order seen.
class PoseReader {
 public:
  explicit PoseReader(dds::DomainParticipant& p) : topics_(Topics::attach(p)) {
    subscriber_ = p.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    dds::DataReaderQos qos;
    if (!subscriber_ || subscriber_->get_datareader_qos_from_profile(profile::relative_pose_reader, qos) !=
                            ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("pose reader: subscriber or profile");
    reader_ = subscriber_->create_datareader(&topics_->relative_pose(), qos);
    if (!reader_) throw std::runtime_error("pose reader: create data reader");
  }
  ~PoseReader() {
    subscriber_->delete_datareader(reader_);
    topics_->participant().delete_subscriber(subscriber_);
  }
  int matched_writers() const {
    dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  void poll() {
    msg::RelativePose m;
    dds::SampleInfo info;
    while (reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        poses.push_back(m);
        disposed.erase(m.neighbour_station_id());  // alive again
      } else if (info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) {
        // Fast DDS 2.9 gives no key with it (get_key_value unsupported): found by its handle.
        for (const std::uint32_t id : {kLeader, kNextLane}) {
          msg::RelativePose key;
          key.ego_station_id(kEgo);
          key.neighbour_station_id(id);
          eprosima::fastrtps::rtps::InstanceHandle_t handle;
          if (type_.getKey(&key, &handle) && handle == info.instance_handle) {
            disposed.insert(id);
            ++disposals;
          }
        }
      }
    }
  }
  std::vector<msg::RelativePose> poses;
  std::set<std::uint32_t> disposed;  // instances not alive at the last poll
  int disposals = 0;

 private:
  std::shared_ptr<Topics> topics_;
  msg::RelativePosePubSubType type_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

// The vehicle side (the crafted streams, and the pose reader) and the service, each on its own
// participant.
struct Wire {
  OwnedParticipant vehicle_side, service_side;
  BeaconPublisher beacons;
  PhotodiodePublisher samples;
  LocalizationService service;
  PoseReader poses;
  std::uint64_t beacons_sent = 0, samples_sent = 0;

  Wire(int domain, const VehicleConfig& ego)
      : vehicle_side(domain),
        service_side(domain),
        beacons(vehicle_side.get(), kReliableWriter),
        samples(vehicle_side.get(), kReliableWriter),
        service(service_side.get(), ego, reliable_options()),
        poses(vehicle_side.get()) {}

  static LocalizationServiceOptions reliable_options() {
    LocalizationServiceOptions o;
    o.beacon_reader_profile = kReliableReader;
    o.photodiode_reader_profile = kReliableReader;
    o.log = {};  // the rejections are the point here
    // Every beacon reaches the service, as in the pipeline without DDS that the counts are
    // compared with; the filter of the beacons by light (BeaconStationFilter) has its own tests.
    o.filter_beacons_by_light = false;
    return o;
  }
  bool matched() {
    return test::wait_until([&] {
      return beacons.matched_readers() >= 1 && samples.matched_readers() >= 1 && service.matched_beacon_writers() >= 1 &&
             service.matched_photodiode_writers() >= 1 && poses.matched_writers() >= 1;
    }, kMatchTimeout);
  }
  void send(const test::DriveEvent& e) {
    if (e.beacon) {
      ASSERT_TRUE(beacons.publish(e.b));
      ++beacons_sent;
      poses.poll();  // as it goes: the reader's own history is bounded too (KEEP_LAST 100)
    } else {
      ASSERT_TRUE(samples.publish(e.p));
      // Paced like a sensor (a few readings per millisecond), so that the two writers' samples
      // reach the service about in the order written.
      if (++samples_sent % 4 == 0) std::this_thread::sleep_for(1ms);
    }
  }
  // Every sample written has reached the service (reliable: none is lost), and the reader has
  // the newest pose of each instance.
  bool delivered() {
    const bool in = test::wait_until([&] {
      const auto s = service.stats().input;
      return s.beacons_received >= beacons_sent && s.samples_received >= samples_sent;
    }, kDeliveryTimeout);
    if (!in) return false;
    // The pose writer keeps the last 20 of each instance (KEEP_LAST): a reader that fell behind
    // has lost older ones, never the newest.
    const std::uint64_t published = service.stats().poses_published;
    return test::wait_until([&] {
      poses.poll();
      return poses.poses.size() >= std::min<std::uint64_t>(published, 20);
    }, kDeliveryTimeout);
  }
};

// Every received pose of the drive (source times shifted by `offset` from the model's).
void expect_true_positions(const Drive& d, const std::vector<msg::RelativePose>& poses, double offset = kEpoch) {
  int checked = 0;
  for (const auto& p : poses) {
    const double t = p.time_s() - offset;
    const auto truth = test::truth(d.ego, neighbour(d, p.neighbour_station_id()), t);
    EXPECT_LE((Eigen::Vector2d(p.x_forward_m(), p.y_left_m()) - truth.position).norm(), kPositionTolerance)
        << p.method() << " of " << p.neighbour_station_id() << " t=" << t;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

void expect_count_near(std::uint64_t actual, std::uint64_t expected, const char* what) {
  EXPECT_NEAR(static_cast<double>(actual), static_cast<double>(expected), kCountTolerance * expected) << what;
}

class FaultTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    load_profiles(std::string(V2VLP_TEST_PROFILES));
    ASSERT_EQ(dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(V2VLP_TEST_FAULT_PROFILES),
              ReturnCode_t::RETCODE_OK);
  }
  int domain() const { return test::test_domain_id(kBinaryOffset); }
};

TEST_F(FaultTest, DuplicatedSamplesAreCountedAndChangeNoPose) {
  const Drive d = make_drive(3.0);
  const test::Stream expected = without_dds(d, d.events);
  ASSERT_GT(expected.poses.size(), 50u);
  Wire w(domain(), d.ego.config);
  ASSERT_TRUE(w.matched());
  for (const auto& e : d.events) {
    w.send(e);
    w.send(e);  // every beacon and every sample twice
  }
  ASSERT_TRUE(w.delivered());
  const ServiceStats st = w.service.stats();
  EXPECT_EQ(st.input.count(RejectReason::duplicate), d.events.size());
  EXPECT_EQ(st.input.rejected_total(), st.input.count(RejectReason::duplicate));
  expect_count_near(st.poses_published, expected.poses.size(), "poses");
  expect_true_positions(d, w.poses.poses);
}

TEST_F(FaultTest, ReorderedSamplesAreCountedAsOutOfOrderAndThePosesStayTrue) {
  const Drive d = make_drive(3.0);
  // Every 5th instant's readings swapped with the next instant's (where neither carries a
  // beacon), and every 10th beacon of the leader swapped with its next.
  std::vector<std::vector<test::DriveEvent>> instants;
  for (const auto& e : d.events) {
    if (instants.empty() || instants.back().front().t != e.t) instants.emplace_back();
    instants.back().push_back(e);
  }
  const auto has_beacon = [](const std::vector<test::DriveEvent>& v) {
    return std::any_of(v.begin(), v.end(), [](const test::DriveEvent& e) { return e.beacon; });
  };
  int swaps = 0;
  for (std::size_t k = 2; k + 1 < instants.size(); k += 5)
    if (!has_beacon(instants[k]) && !has_beacon(instants[k + 1])) {
      std::swap(instants[k], instants[k + 1]);
      ++swaps;
    }
  std::vector<test::DriveEvent> events;
  for (const auto& v : instants) events.insert(events.end(), v.begin(), v.end());
  std::vector<std::size_t> leader_beacons;
  for (std::size_t i = 0; i < events.size(); ++i)
    if (events[i].beacon && events[i].b.station_id == kLeader) leader_beacons.push_back(i);
  for (std::size_t k = 5; k + 1 < leader_beacons.size(); k += 10) std::swap(events[leader_beacons[k]], events[leader_beacons[k + 1]]);
  ASSERT_GT(swaps, 20);

  // The same reordered stream without DDS: what the service must count and publish.
  FrameMatcher reference(d.ego.config, {}, {});
  for (const auto& e : events) e.beacon ? (void)reference.add_beacon(e.b) : (void)reference.add_sample(e.p);
  const std::uint64_t out_of_order = reference.stats().count(RejectReason::out_of_order);
  ASSERT_GT(out_of_order, static_cast<std::uint64_t>(swaps));  // several links per instant
  const test::Stream expected = without_dds(d, events);
  const test::Stream clean = without_dds(d, d.events);

  Wire w(domain(), d.ego.config);
  ASSERT_TRUE(w.matched());
  for (const auto& e : events) w.send(e);
  ASSERT_TRUE(w.delivered());
  const ServiceStats st = w.service.stats();
  EXPECT_EQ(st.input.count(RejectReason::out_of_order), out_of_order);
  EXPECT_EQ(st.input.rejected_total(), out_of_order);
  expect_count_near(st.poses_published, expected.poses.size(), "poses");
  // A reordered reading is lost, not wrong: most poses remain.
  EXPECT_GT(st.poses_published, clean.poses.size() / 2);
  expect_true_positions(d, w.poses.poses);
}

TEST_F(FaultTest, LateSamplesOlderThanTheHistoryAreStaleAndTheGoodOnesAroundThemUnaffected) {
  const Drive d = make_drive(4.5);
  const FrameMatcherOptions matcher;
  // The readings of [0.5, 0.7) s held back and delivered after those of 0.5 s + history_s + 0.5 s.
  constexpr double kFrom = kEpoch + 0.5, kTo = kEpoch + 0.7;
  const double release = kFrom + matcher.history_s + 0.5;
  std::vector<test::DriveEvent> held, events, on_time;
  for (const auto& e : d.events) {
    const bool late = !e.beacon && e.t >= kFrom && e.t < kTo;
    if (late) held.push_back(e);
    else on_time.push_back(e);
    if (!late) events.push_back(e);
    if (!held.empty() && e.t >= release) {
      events.insert(events.end(), held.begin(), held.end());
      held.clear();
    }
  }
  ASSERT_TRUE(held.empty());
  const std::size_t late = events.size() - on_time.size();
  ASSERT_GT(late, 50u);
  // Each is older than its link's newest sample by more than history_s (stale), or, on a link
  // that has gone dark since, by less (out_of_order): the same stream without DDS says which.
  FrameMatcher reference(d.ego.config, {}, {});
  for (const auto& e : events) e.beacon ? (void)reference.add_beacon(e.b) : (void)reference.add_sample(e.p);
  const std::uint64_t stale = reference.stats().count(RejectReason::stale);
  ASSERT_EQ(reference.stats().rejected_total(), late);
  ASSERT_GT(stale, late / 2);
  // Without them at all: what the service must publish.
  const test::Stream expected = without_dds(d, on_time);

  Wire w(domain(), d.ego.config);
  ASSERT_TRUE(w.matched());
  for (const auto& e : events) w.send(e);
  ASSERT_TRUE(w.delivered());
  const ServiceStats st = w.service.stats();
  EXPECT_EQ(st.input.count(RejectReason::stale), stale);
  EXPECT_EQ(st.input.rejected_total(), late) << "every late sample, and nothing else";
  expect_count_near(st.poses_published, expected.poses.size(), "poses");
  expect_true_positions(d, w.poses.poses);
}

// The leader's beacons stop at 1.5 s while its tail lights still reach the ego: its history
// expires history_s later (by the ego's beacon time), the service disposes its pose instance and
// publishes none of it after; the car in the next lane goes on.
TEST_F(FaultTest, ANeighbourWhoseBeaconsStopExpiresAndItsPoseInstanceIsDisposed) {
  const FrameMatcherOptions matcher;
  constexpr double kStop = kEpoch + 1.5;
  const double expiry = kStop + matcher.history_s;
  const Drive d = make_drive(1.5 + matcher.history_s + 1.0);
  std::vector<test::DriveEvent> events;
  for (const auto& e : d.events)
    if (!(e.beacon && e.b.station_id == kLeader && e.t > kStop)) events.push_back(e);

  Wire w(domain(), d.ego.config);
  ASSERT_TRUE(w.matched());
  for (const auto& e : events) w.send(e);
  ASSERT_TRUE(w.delivered());
  ASSERT_TRUE(test::wait_until([&] { w.poses.poll(); return w.poses.disposed.count(kLeader) == 1; }, kMatchTimeout))
      << "the leader's pose instance was not disposed";
  const ServiceStats st = w.service.stats();
  EXPECT_EQ(st.input.neighbours_expired, 1u);
  EXPECT_EQ(st.pose_instances_disposed, 1u);
  EXPECT_EQ(st.neighbours_left, 0u);
  EXPECT_EQ(w.poses.disposed, std::set<std::uint32_t>{kLeader});
  int leader = 0, next_lane_after = 0;
  for (const auto& p : w.poses.poses) {
    if (p.neighbour_station_id() == kLeader) {
      ++leader;
      // Samples after its last beacon wait for a bracket that never closes: none is matched.
      EXPECT_LE(p.time_s(), kStop + 1e-9);
    } else if (p.time_s() > expiry) {
      ++next_lane_after;
    }
  }
  EXPECT_GT(leader, 0);
  EXPECT_GT(next_lane_after, 0) << "the other neighbour's poses go on";
  expect_true_positions(d, w.poses.poses);
}

// The leader's vehicle leaves at 1.5 s: its writer disposes its beacon instance and its light is
// gone. The service ends its stream at once (long before its history would expire).
TEST_F(FaultTest, ANeighbourWhoseBeaconInstanceIsDisposedLeavesAndItsPoseInstanceIsDisposed) {
  constexpr double kLeave = kEpoch + 1.5;
  const Drive d = make_drive(2.5);  // < 1.5 s + history_s: no expiry
  Wire w(domain(), d.ego.config);
  ASSERT_TRUE(w.matched());
  bool left = false;
  for (const auto& e : d.events) {
    if (e.t > kLeave && !left) {
      ASSERT_TRUE(w.beacons.dispose(kLeader));
      left = true;
    }
    const std::uint32_t tx = e.beacon ? e.b.station_id : e.p.tx_station_id;
    if (left && tx == kLeader) continue;
    w.send(e);
  }
  ASSERT_TRUE(w.delivered());
  ASSERT_TRUE(test::wait_until([&] { w.poses.poll(); return w.poses.disposed.count(kLeader) == 1; }, kMatchTimeout))
      << "the leader's pose instance was not disposed";
  const ServiceStats st = w.service.stats();
  EXPECT_EQ(st.neighbours_left, 1u);
  EXPECT_EQ(st.input.neighbours_expired, 0u);
  EXPECT_EQ(st.pose_instances_disposed, 1u);
  int leader = 0;
  for (const auto& p : w.poses.poses)
    if (p.neighbour_station_id() == kLeader) {
      ++leader;
      EXPECT_LE(p.time_s(), kLeave + 1e-9);
    }
  EXPECT_GT(leader, 0);
  expect_true_positions(d, w.poses.poses);
}

// Every source clock (the ego's beacons and samples, the neighbours' beacons) jumps back at 1.5 s
// of the drive, as when the simulation or the vehicles' units restart, by 10 s and by 1000 s
// (more than history_s: a restart). The service counts one time reset (the ego's, which restarts
// every stream), disposes the old poses, and publishes true poses again within kResumeBound of
// the jump: one ego beacon period (0.05 s) to confirm the restart (a jumped beacon alone may be
// a late straggler), the neighbours' first bracket from their next beacon (the one at the jump
// is judged against the ego's old clock: stale), then the snapshot at the first complete instant
// and the window once it holds min_window_readings (two instants of this receiver): two beacon
// periods in all. Measured: 0.05 s.
TEST_F(FaultTest, AfterTheSourceClocksJumpBackThePosesResumeWithinTheBound) {
  constexpr double kJump = 1.5;  // of the drive
  constexpr double kResumeBound = 0.1;
  const Drive d = make_drive(3.0);
  for (const double back : {10.0, 1000.0}) {
    SCOPED_TRACE("jump back by " + std::to_string(back) + " s");
    std::vector<test::DriveEvent> events = d.events;
    for (auto& e : events)
      if (e.t >= kEpoch + kJump) {
        e.t -= back;
        e.b.time_s -= back;
        e.p.time_s -= back;
      }
    const double after = kEpoch + kJump - back;  // the first source time after the jump
    Wire w(domain(), d.ego.config);
    ASSERT_TRUE(w.matched());
    for (const auto& e : events) w.send(e);
    ASSERT_TRUE(w.delivered());
    const ServiceStats st = w.service.stats();
    EXPECT_EQ(st.input.time_resets, 1u);
    EXPECT_EQ(st.pose_instances_disposed, 2u) << "both neighbours' poses of the old time base";
    std::map<std::uint32_t, double> first_after;
    std::vector<msg::RelativePose> before, resumed;
    for (const auto& p : w.poses.poses) {
      if (p.time_s() < kEpoch) {
        resumed.push_back(p);
        auto [it, fresh] = first_after.emplace(p.neighbour_station_id(), p.time_s());
        if (!fresh) it->second = std::min(it->second, p.time_s());
      } else {
        before.push_back(p);
      }
    }
    for (const std::uint32_t id : {kLeader, kNextLane}) {
      ASSERT_EQ(first_after.count(id), 1u) << "no pose of " << id << " after the jump";
      EXPECT_LE(first_after[id] - after, kResumeBound) << "neighbour " << id;
    }
    expect_true_positions(d, before);
    expect_true_positions(d, resumed, kEpoch - back);
  }
}

}  // namespace
}  // namespace fault_test
