#include "v2vlp/sim_bridge/optics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/sim_bridge/fleets.hpp"
#include "v2vlp/sim_bridge/geometry.hpp"

namespace v2vlp::sim_bridge {
namespace {

// The bridge evaluates the same closed form as the hand computation below; they differ by
// rounding only (powers ~1e-7 W, 1e-12 relative).
constexpr double kRelTol = 1e-12;

VehicleConfig car(std::uint32_t station, FleetKind fleet = FleetKind::single) {
  return default_vehicle_config(fleet, {"v" + std::to_string(station), "car", "passenger", 4.5, 1.8}, station);
}

OpticsConfig noiseless() {
  OpticsConfig c;
  c.noise = false;
  return c;
}

PlacedVehicle place(const VehicleConfig& c, double x, double y, double yaw) {
  PlacedVehicle p;
  p.config = &c;
  p.pose.position = {x, y};
  p.pose.yaw = yaw;
  return p;
}

const VisibleLink* find(const std::vector<VisibleLink>& links, std::uint32_t rx, std::uint32_t det, std::uint32_t tx,
                        std::uint32_t led) {
  for (const auto& l : links)
    if (l.rx_station_id == rx && l.detector_id == det && l.tx_station_id == tx && l.led_id == led) return &l;
  return nullptr;
}

TEST(Optics, ReceivedPowerEqualsTheChannelModelForAFollowerBehindALeader) {
  // Leader (1) 14.5 m ahead of the follower (2), both facing east: a 10 m gap.
  const VehicleConfig leader = car(1), follower = car(2);
  Optics optics(noiseless());
  const auto links = optics.visible_links({place(leader, 14.5, 0.0, 0.0), place(follower, 0.0, 0.0, 0.0)});

  // Follower's front photodiode (detector 0) at (2.25, 0) facing east; leader's tail lights at
  // (12.25, -0.7) (LED 0) and (12.25, +0.7) (LED 1) facing west.
  const Emitter& e = leader.find_emitter(0)->emitter;
  const Detector& d = follower.find_detector(0)->detector;
  const double dx = 10.0, dy = 0.7, dist = std::hypot(dx, dy);
  const double cos_phi = dx / dist, cos_theta = dx / dist;  // both angles = atan(0.7 / 10)
  const double k = e.power_w * d.area_m2 * d.gain * (e.lambertian_order + 1.0) / (2.0 * kPi);
  const double by_hand = k * std::pow(cos_phi, e.lambertian_order) * cos_theta / (dist * dist);
  const double model = *Channel(e, d).received_power(Eigen::Vector2d(12.25, -0.7), kPi, Eigen::Vector2d(2.25, 0.0), 0.0);
  EXPECT_NEAR(model, by_hand, kRelTol * by_hand);
  for (std::uint32_t led : {0u, 1u}) {
    const VisibleLink* l = find(links, 2, 0, 1, led);
    ASSERT_NE(l, nullptr) << "tail light " << led << " not seen";
    EXPECT_NEAR(l->power_w, by_hand, kRelTol * by_hand);
    EXPECT_NEAR(l->distance_m, dist, 1e-12);
  }
  // The leader's rear photodiode sees the follower's headlights; nothing else has light:
  // 2 tail lights -> follower front, 2 headlights -> leader rear.
  EXPECT_NE(find(links, 1, 1, 2, 2), nullptr);
  EXPECT_NE(find(links, 1, 1, 2, 3), nullptr);
  EXPECT_EQ(links.size(), 4u);
}

TEST(Optics, ScalesThePowerByTheRainOrFogAttenuation) {
  const VehicleConfig leader = car(1), follower = car(2);
  Optics clear(noiseless());
  OpticsConfig fog_cfg = noiseless();
  fog_cfg.attenuation_db_per_m = 0.2;
  Optics fog(fog_cfg);
  const std::vector<PlacedVehicle> scene = {place(leader, 14.5, 0.0, 0.0), place(follower, 0.0, 0.0, 0.0)};
  const auto a = clear.visible_links(scene), b = fog.visible_links(scene);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(b[i].power_w, a[i].power_w * std::pow(10.0, -0.02 * a[i].distance_m), kRelTol * a[i].power_w);
}

TEST(Optics, ACarBetweenTwoOthersBlocksTheirLink) {
  const VehicleConfig front = car(1), middle = car(2), back = car(3);
  Optics optics(noiseless());
  // Three in one lane, 10 m apart centre to centre.
  const auto with_middle = optics.visible_links(
      {place(front, 20.0, 0.0, 0.0), place(middle, 10.0, 0.0, 0.0), place(back, 0.0, 0.0, 0.0)});
  EXPECT_EQ(find(with_middle, 3, 0, 1, 0), nullptr);  // back cannot see front's tail lights
  EXPECT_EQ(find(with_middle, 3, 0, 1, 1), nullptr);
  EXPECT_EQ(find(with_middle, 1, 1, 3, 2), nullptr);  // nor front the back's headlights
  EXPECT_NE(find(with_middle, 3, 0, 2, 0), nullptr);  // neighbours still see each other
  EXPECT_NE(find(with_middle, 2, 0, 1, 0), nullptr);
  EXPECT_GT(optics.counters().occluded, 0u);

  // Without the middle car, or with it in the next lane (3.5 m over), the link is there.
  Optics optics2(noiseless());
  const auto without = optics2.visible_links({place(front, 20.0, 0.0, 0.0), place(back, 0.0, 0.0, 0.0)});
  EXPECT_NE(find(without, 3, 0, 1, 0), nullptr);
  const auto beside = optics2.visible_links(
      {place(front, 20.0, 0.0, 0.0), place(middle, 10.0, 3.5, 0.0), place(back, 0.0, 0.0, 0.0)});
  EXPECT_NE(find(beside, 3, 0, 1, 0), nullptr);
  EXPECT_NE(find(beside, 3, 0, 1, 1), nullptr);
}

TEST(Optics, GivesNoLightOutsideTheFieldOfViewOrBeyondRange) {
  const VehicleConfig leader = car(1), follower = car(2);
  OpticsConfig cfg = noiseless();
  cfg.max_range_m = 30.0;
  Optics optics(cfg);
  // The follower's front photodiode (FoV 70 deg) sees a tail light at 69 deg off axis but not
  // at 71 deg. Put the leader's right tail light (body (-2.25, -0.7)) there: leader yaw 0 would
  // make the LED face west, so turn the leader to face the photodiode's bearing away.
  for (double off_deg : {69.0, 71.0}) {
    const double b = deg_to_rad(off_deg);
    const Eigen::Vector2d pd(2.25, 0.0);
    const Eigen::Vector2d led = pd + 8.0 * Eigen::Vector2d(std::cos(b), std::sin(b));
    // Leader yaw so that its tail light (boresight yaw + pi) points straight at the photodiode.
    const double yaw = b;
    Pose2 lp;
    lp.yaw = yaw;
    lp.position = led - lp.rotation() * leader.find_emitter(0)->mount;
    const auto links = optics.visible_links({place(leader, lp.position.x(), lp.position.y(), yaw),
                                             place(follower, 0.0, 0.0, 0.0)});
    EXPECT_EQ(find(links, 2, 0, 1, 0) != nullptr, off_deg < 70.0) << off_deg << " deg off axis";
  }
  const auto far = optics.visible_links({place(leader, 40.0, 0.0, 0.0), place(follower, 0.0, 0.0, 0.0)});
  EXPECT_TRUE(far.empty());  // 33.5 m > 30 m
}

TEST(Optics, FindsTheSameLinksThroughItsGridAsByCheckingEveryPair) {
  // Random traffic; the reference recomputes every (emitter, detector) pair of every ordered
  // vehicle pair with the channel model and a brute-force occlusion check.
  Rng rng(77);
  std::uniform_real_distribution<double> xy(-120.0, 120.0), yaw(-kPi, kPi);
  for (int layout = 0; layout < 40; ++layout) {
    std::vector<VehicleConfig> cfgs;
    for (std::uint32_t i = 0; i < 40; ++i) cfgs.push_back(car(i + 1, layout % 2 ? FleetKind::multiface : FleetKind::single));
    std::vector<PlacedVehicle> scene;
    std::vector<Footprint> fps;
    for (auto& c : cfgs) {
      scene.push_back(place(c, xy(rng), xy(rng), yaw(rng)));
      fps.push_back({scene.back().pose, c.length_m, c.width_m});
    }
    OpticsConfig cfg = noiseless();
    cfg.max_range_m = 40.0;
    Optics optics(cfg);
    const auto links = optics.visible_links(scene);
    std::size_t expected = 0;
    for (std::size_t rx = 0; rx < scene.size(); ++rx)
      for (std::size_t tx = 0; tx < scene.size(); ++tx) {
        if (rx == tx) continue;
        for (const auto& det : cfgs[rx].detectors)
          for (const auto& em : cfgs[tx].emitters) {
            const Eigen::Vector2d pd = scene[rx].pose.to_world(det.mount), led = scene[tx].pose.to_world(em.mount);
            if ((led - pd).norm() > cfg.max_range_m) continue;
            const auto p = Channel(em.emitter, det.detector)
                               .received_power(led, scene[tx].pose.yaw + em.boresight_rad, pd,
                                               scene[rx].pose.yaw + det.boresight_rad);
            if (!p) continue;
            bool blocked = false;
            for (std::size_t k = 0; k < scene.size() && !blocked; ++k)
              blocked = k != rx && k != tx && segment_intersects(led, pd, fps[k]);
            if (blocked) continue;
            ++expected;
            const VisibleLink* l = find(links, cfgs[rx].station_id, det.detector_id, cfgs[tx].station_id, em.led_id);
            ASSERT_NE(l, nullptr) << "layout " << layout;
            EXPECT_NEAR(l->power_w, *p, kRelTol * *p);
          }
      }
    EXPECT_EQ(links.size(), expected) << "layout " << layout;
  }
}

TEST(Optics, AddsShotAndThermalNoiseWhoseSpreadMatchesTheModel) {
  OpticsConfig cfg;
  Optics optics(cfg);
  Rng rng(5);
  const double p = 1e-7, area = 39.7e-6;
  const double sigma = optics.reading_sigma_w(p, area);
  ASSERT_GT(sigma, 0.0);
  constexpr int kDraws = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double r = optics.reading_w(p, area, rng) - p;
    sum += r;
    sum2 += r * r;
  }
  // The sample standard deviation of 20000 Gaussian draws is within 3 / sqrt(2 * 20000) = 1.5 %
  // of sigma at 3 standard errors; the mean within 3 sigma / sqrt(20000).
  EXPECT_NEAR(std::sqrt(sum2 / kDraws), sigma, 0.015 * sigma);
  EXPECT_NEAR(sum / kDraws, 0.0, 3.0 * sigma / std::sqrt(double(kDraws)));
  OpticsConfig day = cfg;
  day.lighting = Lighting::day;
  Optics bright(day);
  EXPECT_GT(bright.reading_sigma_w(p, area), sigma);  // daylight shot noise dominates
}

// A receiver reports only the links whose LED identity it can decode: noiseless light of at
// least min_reading_snr reading sigmas. Sliding a leader away from its follower, the tail-light
// links stop exactly where the noiseless power crosses that line; noiseless optics keep them.
TEST(Optics, DeliversOnlyLinksAboveTheDecodingSnr) {
  const VehicleConfig leader = car(1), follower = car(2);
  OpticsConfig cfg;
  Optics noisy(cfg), clean(noiseless());
  const double area = follower.find_detector(0)->detector.area_m2;
  int crossings = 0;
  bool was_visible = true;
  for (double gap = 5.0; gap <= 45.0; gap += 0.25) {
    const std::vector<PlacedVehicle> scene{place(leader, 4.5 + gap, 3.0, 0.0), place(follower, 0.0, 0.0, 0.0)};
    const std::vector<VisibleLink> all = clean.visible_links(scene), decodable = noisy.visible_links(scene);
    const VisibleLink* geometric = find(all, 2, 0, 1, 0);
    if (!geometric) continue;
    const double snr = geometric->power_w / noisy.reading_sigma_w(geometric->power_w, area);
    const bool visible = find(decodable, 2, 0, 1, 0) != nullptr;
    EXPECT_EQ(visible, snr >= cfg.min_reading_snr) << "gap " << gap << " m, snr " << snr;
    if (visible != was_visible) ++crossings;
    was_visible = visible;
  }
  EXPECT_EQ(crossings, 1) << "the scan should cross the decoding threshold once";
  EXPECT_GT(noisy.counters().below_decode_snr, 0u);
  EXPECT_EQ(clean.counters().below_decode_snr, 0u);
}

TEST(OpticsConfig, RejectsInvalidValuesNamingTheField) {
  OpticsConfig c;
  c.attenuation_db_per_m = -1.0;
  try {
    Optics o(c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("attenuation_db_per_m"), std::string::npos);
  }
  c = OpticsConfig{};
  c.max_range_m = NAN;
  EXPECT_THROW(Optics{c}, std::invalid_argument);
  c = OpticsConfig{};
  c.averaged_symbols = 0;
  EXPECT_THROW(Optics{c}, std::invalid_argument);
  c = OpticsConfig{};
  c.min_reading_snr = -1.0;
  EXPECT_THROW(Optics{c}, std::invalid_argument);
}

}  // namespace
}  // namespace v2vlp::sim_bridge
