// MisbehaviourDetector: beacons unit by unit for the kinematics, and drives from the forward
// model through the service's pipeline (drive.hpp: FrameMatcher, detector, the two-sample and
// window estimators side by side) for the light against the claims.
#include "v2vlp/participants/misbehaviour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "drive.hpp"
#include "v2vlp/localization/angles.hpp"

namespace misbehaviour_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;
using v2vlp::test::DriveEvent;
using v2vlp::test::DriveNoise;
using v2vlp::test::Stream;
using v2vlp::test::Vehicle;

constexpr std::uint32_t kEgo = 1, kLeader = 2, kOther = 3;
constexpr double kBeaconPeriod = 0.05;  // 20 Hz, the bridge's default

// The sensors as the bridge simulates them and the estimator assumes them: night shot + thermal
// noise, each compass 0.5 deg white and 0.5 deg constant bias, the odometry noise
// (declared in the beacons).
struct Sensors {
  ShotThermalParams receiver = WindowPoseEstimatorOptions::default_receiver_noise();
  OdometryNoise odometry{0.02, 150e-6 * 9.80665};
  DriveNoise noise() const {
    DriveNoise n;
    n.receiver = &receiver;
    n.compass_white = deg_to_rad(0.5);
    n.compass_bias_sigma = deg_to_rad(0.5);
    n.beacon_period_s = kBeaconPeriod;
    n.odometry = &odometry;
    n.declared_disp_std_m = odometry.odometry_sigma_m(kBeaconPeriod);
    return n;
  }
};

// One vehicle's localization as the service runs it, without DDS.
struct Localizer {
  MisbehaviourDetector detector;
  std::unique_ptr<CompositeEstimator> estimator;
  VehicleConfig ego;
  explicit Localizer(const VehicleConfig& e, MisbehaviourOptions options = {},
                     WindowPoseEstimatorOptions window = {})
      : detector(e.station_id, options), ego(e) {
    std::vector<std::unique_ptr<PoseEstimator>> list;
    list.push_back(std::make_unique<TwoSampleEstimator>());
    list.push_back(std::make_unique<WindowPoseEstimator>(e, v2vlp::test::with_detector(window, detector)));
    estimator = std::make_unique<CompositeEstimator>(std::move(list));
  }
  Stream run(const std::vector<DriveEvent>& events) { return v2vlp::test::feed(ego, events, *estimator, &detector); }
};

int count(const Stream& s, std::uint32_t neighbour, const std::function<bool(const RelativePoseEstimate&)>& pred = {}) {
  return static_cast<int>(std::count_if(s.poses.begin(), s.poses.end(), [&](const RelativePoseEstimate& p) {
    return p.neighbour_station_id == neighbour && (!pred || pred(p));
  }));
}
bool is_ok(const RelativePoseEstimate& p) { return p.status == "ok"; }

// A leader and the ego on one tight bend: the leader gap metres of arc ahead, offset sideways,
// both turning at the same rate about one centre. Speeds and rates of a junction or roundabout:
// 4..8 m/s at 0.2..0.5 rad/s (11..29 deg/s), the lateral acceleration at most 3 m/s^2. crossing:
// the headings pass north (359 -> 1 deg on the wire) in mid-drive.
std::pair<Vehicle, Vehicle> bend(Rng& rng, bool multiface, bool crossing_north, double duration_s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vehicle ego, leader;
  ego.config = v2vlp::testing::car_with_front_receiver(kEgo, multiface);
  leader.config = v2vlp::testing::car_with_tail_lights(kLeader);
  const double v = 4.0 + 4.0 * u(rng);
  double w = (0.2 + 0.3 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0);
  if (std::abs(v * w) > 3.0) w = std::copysign(3.0 / v, w);
  ego.motion.speed = v;
  ego.motion.yaw_rate = w;
  ego.motion.yaw0 = crossing_north ? kPi / 2.0 - w * 0.5 * duration_s : -kPi + 2.0 * kPi * u(rng);
  const double gap = 7.5 + 4.5 * u(rng), offset = -0.3 + 0.6 * u(rng);
  const Pose2 at = ego.motion.at(gap / v);
  leader.motion.p0 = at.to_world(Eigen::Vector2d(0.0, offset));
  leader.motion.yaw0 = at.yaw;
  leader.motion.yaw_rate = w;
  leader.motion.speed = v - offset * w;  // the same centre of turn
  return {ego, leader};
}

// Whether one station's consecutive beacons cross north (heading 359 -> 1 deg or back).
bool crosses_north(const std::vector<DriveEvent>& events, std::uint32_t station) {
  double last = -1.0;
  for (const auto& e : events) {
    if (!e.beacon || e.b.station_id != station) continue;
    if (last >= 0.0 && std::abs(e.b.heading_deg - last) > 180.0) return true;
    last = e.b.heading_deg;
  }
  return false;
}

void tamper(std::vector<DriveEvent>& events, std::uint32_t station, const std::function<void(BeaconData&)>& f) {
  for (auto& e : events)
    if (e.beacon && e.b.station_id == station) f(e.b);
}

// --- Honest traffic --------------------------------------------------------------------------

TEST(MisbehaviourDetector, HonestVehiclesAreNeverFlaggedOverFiftyRandomDrives) {
  // Gentle drives with headings anywhere (random_pair), tight bends at junction yaw rates, bends
  // through north; multi-face and single-photodiode receivers; every sensor noisy as the bridge
  // simulates it. No kinematic check may fire: each is 6 sigma of its noise, ~1e-9 per check.
  // A fit can exceed the light's bounds for a moment where the light is very precise (a
  // neighbour located to millimetres shows the model's own small errors: the liar tests' honest
  // drive 0 has two such windows); that withholds the neighbour's poses while it lasts, and
  // flags nothing unless it lasts persistence_s. None occurs in these drives; 1 % is allowed.
  constexpr int kDrives = 50;
  constexpr double kDuration = 2.5;
  const Sensors sensors;
  Rng rng(20250101);
  MisbehaviourStats total;
  int crossing = 0;
  for (int d = 0; d < kDrives; ++d) {
    const bool multiface = d % 3 != 2;
    auto [ego, leader] = d % 5 < 2 ? v2vlp::test::random_pair(rng, multiface)
                                   : bend(rng, multiface, d % 5 == 4, kDuration);
    const auto events = v2vlp::test::drive_events(ego, {leader}, kDuration, sensors.noise(), &rng);
    if (crosses_north(events, kEgo) || crosses_north(events, kLeader)) ++crossing;
    Localizer loc(ego.config);
    const Stream s = loc.run(events);
    const MisbehaviourStats& m = loc.detector.stats();
    EXPECT_EQ(m.heading_jumps + m.speed_jumps + m.sideways, 0u)
        << "drive " << d << ": heading jumps " << m.heading_jumps << ", speed " << m.speed_jumps << ", sideways "
        << m.sideways;
    EXPECT_EQ(m.flagged, 0u) << "drive " << d;
    EXPECT_GT(count(s, kLeader, is_ok), 0) << "drive " << d;
    total += m;
  }
  EXPECT_EQ(total.samples_withheld, 0u);
  EXPECT_LE(total.misfits + total.heading_disagreements, total.fits_checked / 100)
      << total.misfits << " misfits, " << total.heading_disagreements << " heading disagreements";
  EXPECT_LE(total.poses_withheld, total.fits_checked / 100);
  // The checks ran: ~20 updates per drive (window and snapshot), most of them judged.
  EXPECT_GT(total.fits_checked, static_cast<std::uint64_t>(kDrives * 15));
  // Every fifth drive crosses north by construction (some random ones too).
  EXPECT_GE(crossing, kDrives / 5);
}

TEST(MisbehaviourDetector, ADaylightDriveWeightedWithTheNightBackgroundIsNotFlagged) {
  // A misconfigured localizer (`--day` forgotten): the readings are noisier than the weights say,
  // so most fits fail the estimator's chi-square (poor_fit, 4 per dof), but none comes near the
  // detector's 50: a wrong noise model is not the neighbour's lie.
  Sensors sensors;
  sensors.receiver.background_current_a = ShotThermalParams::day().background_current_a;
  Rng rng(4);
  MisbehaviourStats total;
  EstimatorStats estimated;
  for (int d = 0; d < 6; ++d) {
    auto [ego, leader] = d % 2 ? bend(rng, true, false, 2.5) : v2vlp::test::random_pair(rng, true);
    Localizer loc(ego.config);
    estimated += loc.run(v2vlp::test::drive_events(ego, {leader}, 2.5, sensors.noise(), &rng)).stats;
    total += loc.detector.stats();
  }
  EXPECT_GT(estimated.poor_fit, estimated.fits / 2) << "the misconfiguration should show";
  EXPECT_EQ(total.flagged, 0u);
  EXPECT_EQ(total.misfits, 0u);
  EXPECT_EQ(total.heading_disagreements, 0u);
}

// --- Spoofed claims --------------------------------------------------------------------------

// Drives where the leader's beacons lie (tampered by `lie`) and a second leader in the next lane
// tells the truth. Multi-face receiver, two tail lights each: while the leader is well in view
// the light fixes range, bearing and heading at one instant, so the claims are testable. Where
// it drifts to the edge of the faces (drive 0 of the power lie, after 3.5 s), a 4x power trades
// against range and fits: only the probation withholds those poses.
// blind_ok_min > 0: the estimators alone (detector disabled) publish at least this many ok poses
// of the liar per drive, i.e. the detector is what withholds them.
void expect_liar_flagged_and_never_published(const std::function<void(BeaconData&)>& lie,
                                             const std::function<std::uint64_t(const MisbehaviourStats&)>& evidence,
                                             std::uint32_t seed, int blind_ok_min) {
  constexpr int kDrives = 4;
  constexpr double kDuration = 4.0;  // the lie flags after persistence_s (2 s) of inconsistent fits
  const Sensors sensors;
  Rng rng(seed);
  for (int d = 0; d < kDrives; ++d) {
    auto [ego, leader] = d % 2 ? bend(rng, true, false, kDuration) : v2vlp::test::random_pair(rng, true);
    const double leader_ahead = Pose2{ego.motion.p0, ego.motion.yaw0}.to_body(leader.motion.p0).x();
    const Vehicle other = v2vlp::test::next_lane(ego, kOther, leader_ahead + 2.0);
    auto events = v2vlp::test::drive_events(ego, {leader, other}, kDuration, sensors.noise(), &rng);
    // The truth, for comparison: the honest neighbour's poses must not suffer.
    Localizer honest(ego.config);
    const Stream truthful = honest.run(events);
    // (Its fits may exceed the detector's chi-square for a moment: drive 0's leader, 8 m ahead
    // and 3 m to the right, is located to 5 mm there, and two windows reach 65 per dof.)
    EXPECT_EQ(honest.detector.stats().flagged, 0u) << "drive " << d;
    tamper(events, kLeader, lie);
    if (blind_ok_min > 0) {
      MisbehaviourOptions off;
      off.enabled = false;
      Localizer blind(ego.config, off);
      EXPECT_GE(count(blind.run(events), kLeader, is_ok), blind_ok_min) << "drive " << d;
    }
    Localizer loc(ego.config);
    const Stream s = loc.run(events);
    const MisbehaviourStats& m = loc.detector.stats();
    EXPECT_GE(m.flagged, 1u) << "drive " << d;
    EXPECT_GT(evidence(m), 0u) << "drive " << d;
    EXPECT_EQ(count(s, kLeader, is_ok), 0) << "drive " << d << ": a pose built on the lie published as ok";
    EXPECT_GT(count(truthful, kLeader, is_ok), 20) << "drive " << d << ": the liar's light is in view";
    EXPECT_EQ(count(s, kOther), count(truthful, kOther)) << "drive " << d << ": the honest neighbour lost poses";
    EXPECT_GT(count(s, kOther, is_ok), 20) << "drive " << d;
  }
}

TEST(MisbehaviourDetector, ALedPowerClaimedFourTimesTooHighIsFlaggedAndNoPoseOfItIsPublishedAsOk) {
  // The estimator's own chi-square (4 per dof) already refuses these fits while it tracks the
  // leader; the detector flags the lie, and its probation keeps withholding the poses a fresh
  // search after the exclusion finds where the geometry lets range absorb the power (drive 0).
  expect_liar_flagged_and_never_published(
      [](BeaconData& b) {
        for (auto& e : b.emitters) e.emitter.power_w *= 4.0;
      },
      [](const MisbehaviourStats& m) { return m.misfits; }, 2, 0);
}

TEST(MisbehaviourDetector, AHeadingClaimedThirtyDegreesOffIsFlaggedAndNoPoseOfItIsPublishedAsOk) {
  // The estimators alone publish ok window poses built on the lie in every drive (2-4 in three of
  // the four, 20 or more in the other): the detector is what withholds them. Most of the liar's
  // windows fit worse than their noise (the 30 deg pull of the heading prior against the light),
  // so the bias learner does not take the lie for a bias
  // (WindowPoseEstimatorOptions::bias_learning_max_chi2_sigmas) and those fits stay poor.
  expect_liar_flagged_and_never_published([](BeaconData& b) { b.heading_deg = wrap_360(b.heading_deg + 30.0); },
                                          [](const MisbehaviourStats& m) { return m.heading_disagreements; }, 3, 1);
}

// --- Kinematics ------------------------------------------------------------------------------

// A beacon of station 2 at 20 Hz: heading and its displacement since the previous beacon.
BeaconData beacon(double t, double heading_deg, Eigen::Vector2d displacement = Eigen::Vector2d(0.5, 0.0)) {
  return make_beacon(v2vlp::testing::car_with_tail_lights(kLeader), t, wrap_360(heading_deg), displacement, 0.001);
}

TEST(MisbehaviourDetector, HeadingsAcrossNorthAreASmallTurnNotAJump) {
  MisbehaviourDetector det(kEgo);
  // 36 deg/s through north, both ways (the wire's heading wraps 359 -> 1 deg).
  double t = 0.0, h = 355.0;
  for (int k = 0; k < 40; ++k, t += kBeaconPeriod) det.add_beacon(beacon(t, h += (k < 20 ? 1.8 : -1.8)));
  EXPECT_EQ(det.stats().violations(), 0u);
  EXPECT_FALSE(det.excluded(kLeader, t));
}

TEST(MisbehaviourDetector, AHeadingJumpFasterThanACarTurnsExcludesTheStationFromItsPreviousBeaconForAWhile) {
  const MisbehaviourOptions o;
  MisbehaviourDetector det(kEgo, o);
  // The bound per beacon: 90 deg/s x 0.05 s + 6 sigma of two readings' difference (6 x 0.71 deg)
  // = 8.7 deg; a turn of 8 deg between beacons passes, one of 10 deg does not.
  det.add_beacon(beacon(1.00, 10.0));
  det.add_beacon(beacon(1.05, 18.0));
  EXPECT_EQ(det.stats().heading_jumps, 0u);
  det.add_beacon(beacon(1.10, 28.0));
  EXPECT_EQ(det.stats().heading_jumps, 1u);
  EXPECT_EQ(det.stats().flagged, 1u);
  // Samples between the previous beacon and this one were interpolated on it: excluded too.
  EXPECT_FALSE(det.excluded(kLeader, 1.05 - 1e-3));
  EXPECT_TRUE(det.excluded(kLeader, 1.05));
  EXPECT_TRUE(det.excluded(kLeader, 1.10 + o.exclusion_s));
  EXPECT_FALSE(det.excluded(kLeader, 1.10 + o.exclusion_s + 1e-3));
  // The same turn rate, from the ego's own compass, is not judged.
  det.add_beacon(make_beacon(v2vlp::testing::car_with_front_receiver(kEgo, false), 1.15, 90.0, {0.5, 0.0}, 0.001));
  det.add_beacon(make_beacon(v2vlp::testing::car_with_front_receiver(kEgo, false), 1.20, 120.0, {0.5, 0.0}, 0.001));
  EXPECT_EQ(det.stats().heading_jumps, 1u);
}

// The ego's clock restarted (the service's frame matcher says so): the old time base's state
// goes; its counts stay.
TEST(MisbehaviourDetector, ARestartedClockForgetsTheOldTimeBaseAndKeepsTheCounts) {
  MisbehaviourDetector det(kEgo, {});
  det.add_beacon(beacon(1.00, 10.0));
  det.add_beacon(beacon(1.05, 28.0));
  ASSERT_TRUE(det.excluded(kLeader, 1.05));
  det.restart_clock();
  EXPECT_FALSE(det.excluded(kLeader, 1.05));
  EXPECT_EQ(det.stats().flagged, 1u);
  // The new time base is judged afresh: its first beacon has no predecessor.
  det.add_beacon(beacon(0.10, 90.0));
  det.add_beacon(beacon(0.15, 92.0));
  EXPECT_EQ(det.stats().heading_jumps, 1u);
}

TEST(MisbehaviourDetector, ADisplacementFasterThanACarDrivesIsCountedFromDisplacementsAndOdometers) {
  MisbehaviourDetector det(kEgo);
  // 3.6 m in 0.05 s = 72 m/s > 70 m/s (the bound is 3.5 m + 6 sigma of the declared 1 mm).
  det.add_beacon(beacon(0.00, 0.0));
  det.add_beacon(beacon(0.05, 0.0, {3.4, 0.0}));
  EXPECT_EQ(det.stats().speed_jumps, 0u);
  det.add_beacon(beacon(0.10, 0.0, {3.6, 0.0}));
  EXPECT_EQ(det.stats().speed_jumps, 1u);
  // Two senders under one id, each with its own odometer origin: every switch jumps.
  auto odometer = [](double t, double east) {
    BeaconData b = beacon(t, 90.0);
    b.odometer_m = Eigen::Vector2d(east + 10.0 * t, 0.0);
    b.odometer_variance_m2 = 1e-4;
    b.odometer_epoch = 7;
    return b;
  };
  det.add_beacon(odometer(3.00, 0.0));
  det.add_beacon(odometer(3.05, 0.0));
  EXPECT_EQ(det.stats().speed_jumps, 1u);
  det.add_beacon(odometer(3.10, 250.0));  // the other sender's odometer, 250 m away
  det.add_beacon(odometer(3.15, 0.0));
  EXPECT_EQ(det.stats().speed_jumps, 3u);
}

TEST(MisbehaviourDetector, ADisplacementSidewaysToTheClaimedHeadingIsCountedButATightTurnsSlipIsNot) {
  MisbehaviourDetector det(kEgo);
  // SUMO's right turn at a junction: 2.2 m/s at 48 deg/s, the centre moving 28 deg to the right
  // of the chord (the recorded urban scenario): within the slip of a point 4.5 m ahead of the
  // rear axle on a turn of that radius (2.6 m).
  double t = 0.0, h = 5.0;
  det.add_beacon(beacon(t, h));
  for (int k = 0; k < 10; ++k) det.add_beacon(beacon(t += kBeaconPeriod, h += 2.4, {0.095, -0.053}));
  EXPECT_EQ(det.stats().violations(), 0u);
  // Straight on at 12 m/s, then 0.6 m sideways in one beacon period.
  for (int k = 0; k < 5; ++k) det.add_beacon(beacon(t += kBeaconPeriod, h, {0.6, 0.0}));
  det.add_beacon(beacon(t += kBeaconPeriod, h, {0.05, 0.6}));
  EXPECT_EQ(det.stats().sideways, 1u);
  // Reversing is no violation.
  for (int k = 0; k < 5; ++k) det.add_beacon(beacon(t += kBeaconPeriod, h, {-0.1, 0.0}));
  EXPECT_EQ(det.stats().violations(), 1u);
  // An odometer (world axes) 30 deg off the claimed heading, on a straight road: the heading
  // lies (or the odometer does). 0.5 m per beacon, heading 0 (north, yaw 90 deg), after a second
  // without beacons (so that the turn to north is no jump).
  BeaconData b = beacon(t += 1.0, 0.0);
  const double dir = deg_to_rad(90.0 - 30.0);
  Eigen::Vector2d odo = Eigen::Vector2d::Zero();
  b.odometer_m = odo;
  b.odometer_variance_m2 = 0.0;
  det.add_beacon(b);
  for (int k = 0; k < 3; ++k) {
    b = beacon(t += kBeaconPeriod, 0.0);
    b.odometer_m = odo += 0.5 * Eigen::Vector2d(std::cos(dir), std::sin(dir));
    b.odometer_variance_m2 = 1e-6 * (k + 1);
    det.add_beacon(b);
  }
  EXPECT_EQ(det.stats().sideways, 4u);
}

TEST(MisbehaviourDetector, OneCompassGlitchExcludesTheVehicleBrieflyAndItsPosesResumeAfterTheExclusion) {
  // An honest drive whose leader's compass reads 40 deg off for one beacon at 2 s: two jumps
  // (into and out of the glitch), one exclusion from the beacon before it (1.95 s) to
  // exclusion_s after the last jump (2.05 + 1.5 s). Afterwards the leader is on probation: its
  // first consistent fit (within ~0.2 s of fresh readings) releases it.
  constexpr double kGlitch = 2.0, kDuration = 5.0;
  const MisbehaviourOptions o;
  const Sensors sensors;
  Rng rng(12);
  auto [ego, leader] = v2vlp::test::random_pair(rng, true);
  auto events = v2vlp::test::drive_events(ego, {leader}, kDuration, sensors.noise(), &rng);
  tamper(events, kLeader, [&](BeaconData& b) {
    if (std::abs(b.time_s - kGlitch) < 1e-9) b.heading_deg = wrap_360(b.heading_deg + 40.0);
  });
  Localizer loc(ego.config, o);
  const Stream s = loc.run(events);
  const MisbehaviourStats& m = loc.detector.stats();
  EXPECT_EQ(m.heading_jumps, 2u);
  EXPECT_EQ(m.flagged, 1u);
  EXPECT_GT(m.samples_withheld, 0u);
  const double from = kGlitch - kBeaconPeriod, until = kGlitch + kBeaconPeriod + o.exclusion_s;
  EXPECT_GT(count(s, kLeader, [&](const RelativePoseEstimate& p) { return is_ok(p) && p.time_s < from; }), 10);
  EXPECT_EQ(count(s, kLeader, [&](const RelativePoseEstimate& p) { return p.time_s >= from && p.time_s <= until; }), 0);
  // Accepted again: a fresh window fills in ~0.2 s; from then on one window and one snapshot pose
  // per 0.1 s (the last 1.2 s of the drive: ~20 poses), 10 asserted.
  EXPECT_GT(count(s, kLeader, [&](const RelativePoseEstimate& p) { return is_ok(p) && p.time_s > until; }), 10);
  EXPECT_FALSE(loc.detector.suspect(kLeader));
}

TEST(MisbehaviourDetector, ASecondBeaconStreamUnderARealIdIsExcludedForAsLongAsItLasts) {
  // From 1 s to 3 s a spoofer sends beacons under the leader's id between the leader's own
  // (25 ms after each), claiming a heading 20 deg off: every beacon turns by 20 deg in 25 ms.
  constexpr double kFrom = 1.0, kTo = 3.0, kDuration = 5.5;
  const MisbehaviourOptions o;
  const Sensors sensors;
  Rng rng(13);
  auto [ego, leader] = v2vlp::test::random_pair(rng, true);
  auto events = v2vlp::test::drive_events(ego, {leader}, kDuration, sensors.noise(), &rng);
  std::vector<DriveEvent> forged;
  for (const auto& e : events) {
    if (!e.beacon || e.b.station_id != kLeader || e.t < kFrom - 1e-9 || e.t > kTo + 1e-9) continue;
    DriveEvent f = e;
    f.t = f.b.time_s = e.t + 0.025;
    f.b.heading_deg = wrap_360(e.b.heading_deg + 20.0);
    forged.push_back(f);
  }
  events.insert(events.end(), forged.begin(), forged.end());
  std::stable_sort(events.begin(), events.end(), [](const DriveEvent& a, const DriveEvent& b) {
    if (a.t != b.t) return a.t < b.t;
    return a.beacon && !b.beacon;
  });
  Localizer loc(ego.config, o);
  const Stream s = loc.run(events);
  const MisbehaviourStats& m = loc.detector.stats();
  // Two jumps per forged beacon (into and out of it), one exclusion throughout.
  EXPECT_EQ(m.heading_jumps, 2 * forged.size());
  EXPECT_EQ(m.flagged, 1u);
  const double until = kTo + 0.05 + o.exclusion_s;
  const auto during = [&](const RelativePoseEstimate& p) { return p.time_s >= kFrom && p.time_s <= until; };
  EXPECT_EQ(count(s, kLeader, during), 0);
  EXPECT_GT(count(s, kLeader, [&](const RelativePoseEstimate& p) { return is_ok(p) && p.time_s < kFrom; }), 5);
  EXPECT_GT(count(s, kLeader, [&](const RelativePoseEstimate& p) { return is_ok(p) && p.time_s > until; }), 5);
}

// --- Ids the light never carried ---------------------------------------------------------------

TEST(MisbehaviourDetector, PosesAreOnlyBuiltForStationIdsTheLightCarried) {
  // A spoofer sends beacons under id 9 copying the leader's (same kinematics, same LEDs: "I am
  // the car ahead"); the light carries id 2 only. The estimators see matched photodiode samples,
  // whose id is the one the light decoded: id 9 gets no pose, and the leader's are unaffected.
  constexpr std::uint32_t kGhost = 9;
  const Sensors sensors;
  Rng rng(14);
  auto [ego, leader] = v2vlp::test::random_pair(rng, true);
  auto events = v2vlp::test::drive_events(ego, {leader}, 2.0, sensors.noise(), &rng);
  Localizer honest(ego.config);
  const Stream truthful = honest.run(events);
  std::vector<DriveEvent> ghost;
  for (const auto& e : events)
    if (e.beacon && e.b.station_id == kLeader) {
      ghost.push_back(e);
      ghost.back().b.station_id = kGhost;
    }
  events.insert(events.end(), ghost.begin(), ghost.end());
  std::stable_sort(events.begin(), events.end(), [](const DriveEvent& a, const DriveEvent& b) {
    if (a.t != b.t) return a.t < b.t;
    return a.beacon && !b.beacon;
  });
  Localizer loc(ego.config);
  const Stream s = loc.run(events);
  EXPECT_EQ(count(s, kGhost), 0);
  EXPECT_EQ(count(s, kLeader), count(truthful, kLeader));
  EXPECT_GT(count(s, kLeader, is_ok), 20);
}

TEST(MisbehaviourDetector, DisabledItJudgesAndWithholdsNothing) {
  MisbehaviourOptions o;
  o.enabled = false;
  MisbehaviourDetector det(kEgo, o);
  det.add_beacon(beacon(1.00, 10.0));
  det.add_beacon(beacon(1.05, 90.0, {30.0, 30.0}));
  EXPECT_EQ(det.stats().violations(), 0u);
  EXPECT_FALSE(det.excluded(kLeader, 1.05));
  RelativePoseEstimate p;
  p.neighbour_station_id = kLeader;
  p.time_s = 1.05;
  EXPECT_EQ(det.filter({p}).size(), 1u);
}

TEST(MisbehaviourDetector, InvalidOptionsThrowNamingTheField) {
  auto expect_throw = [](MisbehaviourOptions o, const std::string& field) {
    try {
      MisbehaviourDetector d(kEgo, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  MisbehaviourOptions o;
  o.max_yaw_rate_rad_s = 0.0;
  expect_throw(o, "max_yaw_rate_rad_s");
  o = {};
  o.max_speed_mps = std::numeric_limits<double>::quiet_NaN();
  expect_throw(o, "max_speed_mps");
  o = {};
  o.exclusion_s = -1.0;
  expect_throw(o, "exclusion_s");
  o = {};
  o.max_chi2_per_dof = std::numeric_limits<double>::infinity();
  expect_throw(o, "max_chi2_per_dof");
  o = {};
  o.persistence_s = -0.5;
  expect_throw(o, "persistence_s");
}

}  // namespace
}  // namespace misbehaviour_test
