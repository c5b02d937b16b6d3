// SUMO's own faults, end to end: scenarios/teleport (a blocked lane with a 3 s time-to-teleport)
// in embedded SUMO -> the bridge -> real Fast DDS -> one LocalizationService per vehicle, as the
// demo runs them, on one participant of a domain of its own. SUMO really teleports the jammed
// cars past the blocker and they arrive while the blocker sees them. Checked against the truth:
//  - no window is ever fitted across a jump (every reading of a fit after a teleport is from
//    after it), and no published pose around a teleport is off by more than kPoseToleranceM;
//  - poses of a teleported car resume once it is back in view;
//  - no pose of a car that arrived is published after it left.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "test_domain.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"
#include "v2vlp/sim_bridge/dds_sink.hpp"

namespace v2vlp::sim_bridge {
namespace {

using namespace std::chrono_literals;
namespace vp = v2vlp::participants;

// tests/sumo's bridge_dds_test takes offsets 200.. of the domain range; this binary 220..
constexpr int kBinaryOffset = 220;
// The scenario's step (the bridge's default) and a slack for times that are sums of steps.
constexpr double kStepS = 0.05;
constexpr double kTimeEpsS = 1e-6;
// A teleport moves a car at least this far between two steps: the jammed cars stand still before
// it, and 3 m/s (the exit's limit) covers 0.3 m in the two steps around a one-step absence.
constexpr double kMinJumpM = 5.0;
// A published pose may be off by at most this: the estimator publishes only fits whose position
// sigma along the worst axis is at most 1 m (max_position_sigma_m), so 3 m is 3 sigma of the
// least certain pose it publishes. A window fitted across a jump of several metres (the cars
// jump 16 m, from behind the blocker to ahead of it) does not explain its readings, or puts the
// car metres away from where it is.
constexpr double kPoseToleranceM = 3.0;
// Poses around a teleport: from one window (1 s) before the jump to two after it.
constexpr double kAroundS = 2.0;
// After the bridge's last step: poses still on their way (the service's writer is RELIABLE and,
// in one process, delivers on the publishing thread; this only bounds a failure).
constexpr auto kDrainTimeout = 2s;

struct TruthRow {
  double time_s;
  Pose2 pose;
};

// What the bridge made, as the test needs it: every vehicle's truth and its comings and goings.
struct Recorder : BridgeSink {
  std::map<std::uint32_t, std::vector<TruthRow>> truth;
  std::map<std::uint32_t, std::string> sumo_ids;
  std::map<std::uint32_t, double> arrived_s, vanished_s;
  std::map<std::uint32_t, std::vector<Beacon>> beacons;
  void on_vehicle_appeared(const VehicleAppeared& e) override { sumo_ids[e.station_id] = e.description.sumo_id; }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override {
    (e.reason == DisappearReason::arrived ? arrived_s : vanished_s).emplace(e.station_id, e.time_s);  // the first
  }
  void on_beacon(const Beacon& b) override { beacons[b.station_id].push_back(b); }
  void on_ground_truth(const GroundTruth& g) override { truth[g.station_id].push_back({g.time_s, g.pose}); }

  // The bridge's motion model between two consecutive steps: linear in position and in yaw (the
  // short way). A vehicle absent at a step (teleporting) has no truth between that step's
  // neighbours: only at the step times where it is present.
  std::optional<Pose2> truth_at(std::uint32_t station, double t) const {
    const auto it = truth.find(station);
    if (it == truth.end()) return std::nullopt;
    const auto& rows = it->second;
    const auto after = std::lower_bound(rows.begin(), rows.end(), t - kTimeEpsS,
                                        [](const TruthRow& r, double v) { return r.time_s < v; });
    if (after == rows.end()) return std::nullopt;
    if (std::abs(after->time_s - t) <= kTimeEpsS) return after->pose;
    if (after == rows.begin()) return std::nullopt;
    const TruthRow& before = *(after - 1);
    if (after->time_s - before.time_s > kStepS + kTimeEpsS) return std::nullopt;  // a gap: absent in between
    const double a = (t - before.time_s) / (after->time_s - before.time_s);
    Pose2 p;
    p.position = (1.0 - a) * before.pose.position + a * after->pose.position;
    p.yaw = wrap_pi(before.pose.yaw + a * angle_diff(before.pose.yaw, after->pose.yaw));
    return p;
  }
};

// A teleport as the truth shows it: absent for at least one step, back elsewhere.
struct Jump {
  std::uint32_t station;
  double last_before_s, first_after_s;
  double distance_m;
};

std::vector<Jump> jumps_in(const Recorder& r) {
  std::vector<Jump> out;
  for (const auto& [station, rows] : r.truth)
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const double gap = rows[i].time_s - rows[i - 1].time_s;
      const double d = (rows[i].pose.position - rows[i - 1].pose.position).norm();
      if (gap > kStepS + kTimeEpsS) out.push_back({station, rows[i - 1].time_s, rows[i].time_s, d});
    }
  return out;
}

// One window fit as the service's estimator saw it (copied out of the report).
struct Fit {
  std::uint32_t ego, neighbour;
  double reference_s, oldest_reading_s;
  bool published;
};

struct Pose {
  std::uint32_t ego, neighbour;
  double time_s, x, y;
  std::string method;
  double received_at_sim_s;  // the bridge's time when it arrived
};

// One LocalizationService per vehicle on the network, created when it appears and destroyed when
// it leaves (as `v2vlp demo` runs them); their counters are kept when they go.
class Services : public BridgeSink {
 public:
  Services(eprosima::fastdds::dds::DomainParticipant& p, vp::LocalizationServiceOptions o)
      : participant_(p), options_(std::move(o)) {}
  void on_vehicle_appeared(const VehicleAppeared& e) override {
    services_[e.station_id] = std::make_unique<vp::LocalizationService>(participant_, e.config, options_);
  }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override {
    const auto it = services_.find(e.station_id);
    if (it == services_.end()) return;
    retired_[e.station_id] = it->second->stats();
    services_.erase(it);
  }
  std::map<std::uint32_t, vp::ServiceStats> stats() const {
    auto all = retired_;
    for (const auto& [id, s] : services_) all[id] = s->stats();
    return all;
  }
  void clear() {
    for (const auto& [id, s] : services_) retired_[id] = s->stats();
    services_.clear();
  }

 private:
  eprosima::fastdds::dds::DomainParticipant& participant_;
  vp::LocalizationServiceOptions options_;
  std::map<std::uint32_t, std::unique_ptr<vp::LocalizationService>> services_;
  std::map<std::uint32_t, vp::ServiceStats> retired_;
};

bool involves(std::uint32_t ego, std::uint32_t neighbour, std::uint32_t station) {
  return ego == station || neighbour == station;
}

TEST(BridgeFaults, TeleportedCarsRestartTheirWindowsAndArrivedCarsGetNoMorePoses) {
  vp::load_profiles(std::string(V2VLP_TEST_PROFILES));
  vp::OwnedParticipant participant(test::test_domain_id(kBinaryOffset));

  std::mutex m;
  std::vector<Fit> fits;
  std::vector<Pose> poses;
  std::uint64_t log_lines = 0;
  double sim_time = 0.0;  // the bridge's, under m

  vp::LocalizationServiceOptions options;  // the defaults: both estimators, misbehaviour checks on
  options.window.on_fit = [&](const vp::WindowFitReport& r) {
    double oldest = r.time_s;
    for (const RssObservation& o : r.problem.observations) oldest = std::min(oldest, o.time_s);
    std::lock_guard<std::mutex> lock(m);
    fits.push_back({r.ego_station_id, r.neighbour_station_id, r.time_s, oldest, r.published});
  };
  options.log = [&](const std::string&) {  // rejected inputs (noise below zero): counted, not printed
    std::lock_guard<std::mutex> lock(m);
    ++log_lines;
  };
  vp::RelativePoseSubscription pose_sub(participant.get(), [&](const msg::RelativePose& p) {
    std::lock_guard<std::mutex> lock(m);
    poses.push_back({p.ego_station_id(), p.neighbour_station_id(), p.time_s(), p.x_forward_m(), p.y_left_m(),
                     std::string(p.method()), sim_time});
  });

  LibsumoOptions so;
  so.sumocfg = std::string(V2VLP_SCENARIOS_DIR) + "/teleport/teleport.sumocfg";
  so.step_length_s = kStepS;
  auto sumo = make_libsumo_simulation(so);
  Bridge bridge(*sumo, BridgeConfig{});
  Recorder rec;
  Services services(participant.get(), options);
  DdsSink dds(participant.get());
  bridge.add_sink(rec);
  bridge.add_sink(services);  // a new vehicle's readers exist before the DDS sink publishes for it
  bridge.add_sink(dds);
  while (bridge.time_s() < sumo->end_time_s() - kTimeEpsS) {
    bridge.step();
    std::lock_guard<std::mutex> lock(m);
    sim_time = bridge.time_s();
  }
  std::size_t n_poses = 0;
  test::wait_until([&] {  // nothing more arriving
    std::lock_guard<std::mutex> lock(m);
    const bool still = poses.size() != n_poses;
    n_poses = poses.size();
    return !still;
  }, kDrainTimeout);
  services.clear();
  EXPECT_EQ(dds.rejected().total(), 0u);

  std::lock_guard<std::mutex> lock(m);
  const BridgeCounters& c = bridge.counters();
  const std::vector<Jump> jumps = jumps_in(rec);
  std::printf("%llu steps, %llu vehicles, %llu teleports (%zu jumps in the truth), %zu arrived, %zu vanished; "
              "%zu fits, %zu poses, %llu log lines\n",
              static_cast<unsigned long long>(c.steps), static_cast<unsigned long long>(c.appeared),
              static_cast<unsigned long long>(c.teleports), jumps.size(), rec.arrived_s.size(), rec.vanished_s.size(),
              fits.size(), poses.size(), static_cast<unsigned long long>(log_lines));
  for (const Jump& j : jumps)
    std::printf("  %s (station %u) jumped %.1f m: last seen %.2f s, back %.2f s\n", rec.sumo_ids[j.station].c_str(),
                j.station, j.distance_m, j.last_before_s, j.first_after_s);

  // What SUMO did: every teleport the bridge counted is a jump in the truth, no car vanished.
  ASSERT_GE(c.teleports, 1u) << "the scenario must make SUMO teleport";
  EXPECT_EQ(jumps.size(), c.teleports);
  EXPECT_TRUE(rec.vanished_s.empty());
  ASSERT_GE(rec.arrived_s.size(), 1u);

  const auto error_of = [&](const Pose& p) -> std::optional<double> {
    const auto e = rec.truth_at(p.ego, p.time_s), n = rec.truth_at(p.neighbour, p.time_s);
    if (!e || !n) return std::nullopt;
    const Eigen::Vector2d truth = e->to_body(n->position);
    return (Eigen::Vector2d(p.x, p.y) - truth).norm();
  };

  std::size_t teleports_in_links = 0;
  for (const Jump& j : jumps) {
    const std::string& name = rec.sumo_ids[j.station];
    EXPECT_GE(j.distance_m, kMinJumpM) << name;
    // The first beacon after the jump carries no displacement and starts a new odometer epoch.
    const auto& b = rec.beacons[j.station];
    const auto first_after = std::find_if(b.begin(), b.end(), [&](const Beacon& x) { return x.time_s > j.last_before_s; });
    ASSERT_NE(first_after, b.end()) << name;
    EXPECT_FALSE(first_after->displacement_valid) << name;
    ASSERT_NE(first_after, b.begin());
    EXPECT_EQ(first_after->odometer_epoch, (first_after - 1)->odometer_epoch + 1) << name;

    // Localized before the jump: a published window pose of one of its links.
    const bool linked_before = std::any_of(poses.begin(), poses.end(), [&](const Pose& p) {
      return involves(p.ego, p.neighbour, j.station) && p.time_s <= j.last_before_s && p.method == "window";
    });
    teleports_in_links += linked_before;

    // The window restarts: no fit after the jump holds a reading from before it.
    std::size_t fits_after = 0;
    for (const Fit& f : fits) {
      if (!involves(f.ego, f.neighbour, j.station) || f.reference_s < j.first_after_s - kTimeEpsS) continue;
      ++fits_after;
      EXPECT_GE(f.oldest_reading_s, j.first_after_s - kTimeEpsS)
          << name << ": fit of " << f.ego << " <- " << f.neighbour << " at " << f.reference_s
          << " s holds a reading of " << f.oldest_reading_s << " s, before the jump";
    }
    // No pose while it was away; none around the jump far from the truth.
    std::size_t checked = 0;
    double worst_m = 0.0;
    for (const Pose& p : poses) {
      if (!involves(p.ego, p.neighbour, j.station)) continue;
      EXPECT_FALSE(p.time_s > j.last_before_s + kTimeEpsS && p.time_s < j.first_after_s - kTimeEpsS)
          << name << ": a pose at " << p.time_s << " s, while it was away";
      if (p.time_s < j.last_before_s - kAroundS || p.time_s > j.first_after_s + kAroundS) continue;
      const auto err = error_of(p);
      ASSERT_TRUE(err.has_value()) << "no truth for the pose at " << p.time_s;
      ++checked;
      worst_m = std::max(worst_m, *err);
      EXPECT_LE(*err, kPoseToleranceM) << name << ": " << p.method << " pose of " << p.ego << " <- " << p.neighbour
                                       << " at " << p.time_s << " s is " << *err << " m off";
    }
    // Poses of it resume once it is back in view (the blocker sees it ahead).
    std::size_t after = 0;
    double first_pose_after_s = 0.0;
    for (const Pose& p : poses) {
      if (!involves(p.ego, p.neighbour, j.station) || p.time_s < j.first_after_s - kTimeEpsS) continue;
      first_pose_after_s = after++ == 0 ? p.time_s : std::min(first_pose_after_s, p.time_s);
    }
    std::printf("  %s: %zu fits after the jump, %zu poses within %.0f s of it (worst %.2f m off), %zu after it "
                "(the first at %.2f s)\n",
                name.c_str(), fits_after, checked, kAroundS, worst_m, after, first_pose_after_s);
    EXPECT_GT(fits_after, 0u) << name;
    EXPECT_GT(after, 0u) << name << ": no pose after the teleport";
  }
  EXPECT_GE(teleports_in_links, 1u) << "no teleported car was localized before its jump";

  // Arrivals: each car that left was in its neighbours' windows when it did, and no pose of it
  // comes after it left: none of a later time, none published later than the matcher's history.
  const double history_s = options.matcher.history_s;
  std::size_t arrived_in_windows = 0;
  for (const auto& arrival : rec.arrived_s) {
    const std::uint32_t station = arrival.first;  // named copies: lambdas cannot capture bindings (C++17)
    const double left_s = arrival.second;
    const std::string& name = rec.sumo_ids[station];
    const bool in_window = std::any_of(fits.begin(), fits.end(), [&](const Fit& f) {
      return f.neighbour == station && f.reference_s > left_s - options.window.window_s;
    });
    arrived_in_windows += in_window;
    double last_pose_s = 0.0;
    for (const Pose& p : poses)
      if (involves(p.ego, p.neighbour, station)) last_pose_s = std::max(last_pose_s, p.time_s);
    std::printf("  %s arrived at %.2f s, %s a neighbour's window; its last pose at %.2f s\n", name.c_str(), left_s,
                in_window ? "in" : "not in", last_pose_s);
    for (const Pose& p : poses) {
      if (!involves(p.ego, p.neighbour, station)) continue;
      EXPECT_LE(p.time_s, left_s + kTimeEpsS) << name << " left at " << left_s << " s; a pose of " << p.time_s << " s";
      EXPECT_LE(p.received_at_sim_s, left_s + history_s + kTimeEpsS)
          << name << " left at " << left_s << " s; a pose published at " << p.received_at_sim_s << " s";
    }
  }
  EXPECT_GE(arrived_in_windows, 1u) << "no car arrived while a neighbour's window held it";

  // The services' own account: windows too short to fit after each restart, and no car taken for
  // a misbehaving one (a teleport is SUMO's, not a forged stream: its beacon says so).
  for (const auto& [station, st] : services.stats()) {
    std::printf("  service of %s: %llu beacons, %llu samples matched, %llu fits, %llu too few readings, "
                "%llu poses, %llu flagged\n",
                rec.sumo_ids[station].c_str(), static_cast<unsigned long long>(st.input.beacons_accepted),
                static_cast<unsigned long long>(st.input.samples_matched),
                static_cast<unsigned long long>(st.estimator.fits),
                static_cast<unsigned long long>(st.estimator.too_few_readings),
                static_cast<unsigned long long>(st.poses_published),
                static_cast<unsigned long long>(st.misbehaviour.flagged));
    EXPECT_EQ(st.misbehaviour.flagged, 0u) << rec.sumo_ids[station];
    EXPECT_EQ(st.misbehaviour.violations(), 0u) << rec.sumo_ids[station];
  }
}

}  // namespace
}  // namespace v2vlp::sim_bridge
