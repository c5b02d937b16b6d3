// Beacon and photodiode sample validation: a stream of beacons and samples as they arrive from
// DDS (the deserialized IDL types: either CDR payloads through the generated type support, the
// very bytes a peer can send, or messages whose every field is an arbitrary double) through the
// wire conversion into the FrameMatcher, and its matched samples into the TwoSampleEstimator.
// Whatever arrives: no crash, every matched sample holds finite values, and no published pose
// holds a NaN or inf.
//
// Layout, repeated: op byte (op % 4: 0 beacon fields, 1 sample fields, 2 beacon CDR,
// 3 sample CDR), then
//   beacon fields: station u8 (% 4), time, heading, std, speed, yaw rate, fwd, left, disp std,
//                  odom east, odom north, odom variance (f64), odom epoch u8 (% 3), length,
//                  width (f64), n u8 (% 10) emitters of: led u8 (% 4), power, order, x, y,
//                  boresight_deg (f64)
//   sample fields: rx u8 (% 4), detector u8 (% 2), tx u8 (% 4), led u8 (% 4), time, rss (f64)
//   CDR:           length u16, payload bytes (encapsulation header first)
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include "fuzz_input.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/estimator.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/wire.hpp"
#include "v2vlp_typesPubSubTypes.h"

namespace {

using namespace v2vlp;
using namespace v2vlp::participants;

constexpr std::uint32_t kEgo = 1;

VehicleConfig ego_config() {
  VehicleConfig v;
  v.station_id = kEgo;
  Detector d;
  d.area_m2 = 39.7e-6;
  d.fov_rad = deg_to_rad(70.0);
  d.gain = Detector::concentrator_gain(1.5, d.fov_rad);
  // Detector 0 on the rotation axis (the seed's rig: a turn leaves the link length unchanged, so
  // the two-sample estimator pairs samples across it); detector 1 a front corner face.
  v.detectors.push_back({0, d, Eigen::Vector2d(0.0, 0.0), 0.0});
  v.detectors.push_back({1, d, Eigen::Vector2d(2.25, 0.9), deg_to_rad(35.0)});
  return v;
}

// The generated type support's deserialize, as a DataReader calls it on a received payload.
template <class PubSubType, class Message>
bool decode(const std::string& bytes, Message& out) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  PubSubType type;
  try {
    return type.deserialize(&payload, &out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    // The generated code catches only NotEnoughMemoryException; a payload with an unknown
    // encapsulation kind throws BadParamException out of it. The type support Topics registers
    // (participants/src/topics.cpp) turns that into a failed deserialization, as here.
    return false;
  }
}

msg::Beacon beacon_fields(fuzz::Input& in) {
  msg::Beacon b;
  b.station_id(in.u8() % 4);
  b.time_s(in.f64());
  b.heading_deg(in.f64());
  b.heading_std_deg(in.f64());
  b.speed_mps(in.f64());
  b.yaw_rate_deg_s(in.f64());
  b.disp_forward_m(in.f64());
  b.disp_left_m(in.f64());
  b.disp_std_m(in.f64());
  b.odom_east_m(in.f64());
  b.odom_north_m(in.f64());
  b.odom_variance_m2(in.f64());
  b.odom_epoch(in.u8() % 3);
  b.length_m(in.f64());
  b.width_m(in.f64());
  std::vector<msg::EmitterInfo> emitters(in.u8() % 10);
  for (auto& e : emitters) {
    e.led_id(in.u8() % 4);
    e.power_w(in.f64());
    e.lambertian_order(in.f64());
    e.x_m(in.f64());
    e.y_m(in.f64());
    e.boresight_deg(in.f64());
  }
  b.emitters(emitters);
  return b;
}

msg::PhotodiodeSample sample_fields(fuzz::Input& in) {
  msg::PhotodiodeSample s;
  s.rx_station_id(in.u8() % 4);
  s.detector_id(in.u8() % 2);
  s.tx_station_id(in.u8() % 4);
  s.led_id(in.u8() % 4);
  s.time_s(in.f64());
  s.rss_w(in.f64());
  return s;
}

void check_matched(const MatchedSample& m) {
  V2VLP_FUZZ_CHECK(std::isfinite(m.time_s) && std::isfinite(m.rss_w) && m.rss_w > 0.0);
  V2VLP_FUZZ_CHECK(std::isfinite(m.tx_yaw) && std::isfinite(m.rx_yaw));
  V2VLP_FUZZ_CHECK(std::abs(m.tx_yaw) <= kPi && std::abs(m.rx_yaw) <= kPi);
  V2VLP_FUZZ_CHECK(m.tx_odometry.allFinite() && m.rx_odometry.allFinite());
  V2VLP_FUZZ_CHECK(std::isfinite(m.emitter.emitter.power_w) && m.emitter.emitter.power_w > 0.0);
  V2VLP_FUZZ_CHECK(std::isfinite(m.emitter.emitter.lambertian_order) && m.emitter.emitter.lambertian_order > 0.0);
  V2VLP_FUZZ_CHECK(m.emitter.mount.allFinite() && std::isfinite(m.emitter.boresight_rad));
  V2VLP_FUZZ_CHECK(m.rx_station_id == kEgo && m.tx_station_id != kEgo);
  // The beacons since the neighbour's previous sample: in time order inside [since, time_s).
  V2VLP_FUZZ_CHECK(!std::isnan(m.beacons_since_s) || (m.tx_beacons.empty() && m.rx_beacons.empty()));
  for (const auto* beacons : {&m.tx_beacons, &m.rx_beacons}) {
    double previous = m.beacons_since_s;
    for (const auto& b : *beacons) {
      V2VLP_FUZZ_CHECK(b.time_s >= previous && b.time_s < m.time_s);
      V2VLP_FUZZ_CHECK(std::isfinite(b.yaw) && b.odometry.allFinite() && std::isfinite(b.variance));
      previous = b.time_s;
    }
  }
}

void check_pose(const RelativePoseEstimate& p) {
  V2VLP_FUZZ_CHECK(std::isfinite(p.time_s));
  V2VLP_FUZZ_CHECK(p.position_body.allFinite() && std::isfinite(p.relative_yaw));
  V2VLP_FUZZ_CHECK(!p.covariance || p.covariance->allFinite());
  const msg::RelativePose wire = to_msg(p);  // what is published
  V2VLP_FUZZ_CHECK(std::isfinite(wire.x_forward_m()) && std::isfinite(wire.y_left_m()) &&
                   std::isfinite(wire.relative_heading_deg()) && std::isfinite(wire.range_m()) &&
                   std::isfinite(wire.bearing_deg()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  FrameMatcherOptions options;
  options.max_pending = 64;  // small, so that the overflow path is reachable
  FrameMatcher matcher(ego_config(), options, {});
  TwoSampleEstimator estimator;
  for (int op = 0; op < 256 && !in.empty(); ++op) {
    std::vector<MatchedSample> matched;
    switch (in.u8() % 4) {
      case 0: matched = matcher.add_beacon(from_msg(beacon_fields(in))); break;
      case 1: matched = matcher.add_sample(from_msg(sample_fields(in))); break;
      case 2: {
        msg::Beacon b;
        if (decode<msg::BeaconPubSubType>(in.bytes(1024), b)) matched = matcher.add_beacon(from_msg(b));
        break;
      }
      default: {
        msg::PhotodiodeSample s;
        if (decode<msg::PhotodiodeSamplePubSubType>(in.bytes(256), s)) matched = matcher.add_sample(from_msg(s));
        break;
      }
    }
    V2VLP_FUZZ_CHECK(matcher.pending() <= options.max_pending);
    for (const auto& m : matched) {
      check_matched(m);
      for (const auto& pose : estimator.add(m)) check_pose(pose);
    }
  }
  const InputStats& st = matcher.stats();
  V2VLP_FUZZ_CHECK(st.beacons_accepted <= st.beacons_received && st.samples_matched <= st.samples_received);
  return 0;
}
