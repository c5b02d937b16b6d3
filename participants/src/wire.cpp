#include "v2vlp/participants/wire.hpp"

#include <cmath>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::participants {

double boresight_yaw_to_deg(double boresight_rad) { return wrap_360(-rad_to_deg(boresight_rad)); }
double boresight_deg_to_yaw(double boresight_deg) { return wrap_pi(-deg_to_rad(boresight_deg)); }

msg::GroundTruth to_msg(const GroundTruthData& t) {
  msg::GroundTruth m;
  m.station_id(t.station_id);
  m.time_s(t.time_s);
  m.x_m(t.x_m);
  m.y_m(t.y_m);
  m.heading_deg(t.heading_deg);
  return m;
}

msg::StationInfo to_msg(const StationInfoData& info) {
  msg::StationInfo m;
  m.station_id(info.station_id);
  m.sumo_id(info.sumo_id);
  m.vehicle_type(info.vehicle_type);
  m.vehicle_class(info.vehicle_class);
  m.length_m(info.length_m);
  m.width_m(info.width_m);
  return m;
}

msg::Beacon to_msg(const BeaconData& b) {
  msg::Beacon m;
  m.station_id(b.station_id);
  m.time_s(b.time_s);
  m.heading_deg(b.heading_deg);
  m.heading_std_deg(b.heading_std_deg);
  m.speed_mps(b.speed_mps);
  m.yaw_rate_deg_s(b.yaw_rate_deg_s);
  m.disp_forward_m(b.displacement_m.x());
  m.disp_left_m(b.displacement_m.y());
  m.disp_std_m(b.displacement_std_m);
  m.odom_east_m(b.odometer_m.x());
  m.odom_north_m(b.odometer_m.y());
  m.odom_variance_m2(b.odometer_variance_m2);
  m.odom_epoch(b.odometer_epoch);
  m.length_m(b.length_m);
  m.width_m(b.width_m);
  std::vector<msg::EmitterInfo> emitters;
  for (const auto& e : b.emitters) {
    if (emitters.size() == msg::MAX_EMITTERS) break;  // the IDL bound; more do not serialise
    msg::EmitterInfo info;
    info.led_id(e.led_id);
    info.power_w(e.emitter.power_w);
    info.lambertian_order(e.emitter.lambertian_order);
    info.x_m(e.mount.x());
    info.y_m(e.mount.y());
    info.boresight_deg(boresight_yaw_to_deg(e.boresight_rad));
    emitters.push_back(info);
  }
  m.emitters(std::move(emitters));
  return m;
}

BeaconData from_msg(const msg::Beacon& m) {
  BeaconData b;
  b.station_id = m.station_id();
  b.time_s = m.time_s();
  b.heading_deg = m.heading_deg();
  b.heading_std_deg = m.heading_std_deg();
  b.speed_mps = m.speed_mps();
  b.yaw_rate_deg_s = m.yaw_rate_deg_s();
  b.displacement_m = {m.disp_forward_m(), m.disp_left_m()};
  b.displacement_std_m = m.disp_std_m();
  b.odometer_m = {m.odom_east_m(), m.odom_north_m()};
  b.odometer_variance_m2 = m.odom_variance_m2();
  b.odometer_epoch = m.odom_epoch();
  b.length_m = m.length_m();
  b.width_m = m.width_m();
  for (const auto& info : m.emitters()) {
    MountedEmitter e;
    e.led_id = info.led_id();
    e.emitter.power_w = info.power_w();
    e.emitter.lambertian_order = info.lambertian_order();
    e.mount = {info.x_m(), info.y_m()};
    e.boresight_rad = std::isfinite(info.boresight_deg()) ? boresight_deg_to_yaw(info.boresight_deg())
                                                          : info.boresight_deg();
    b.emitters.push_back(e);
  }
  return b;
}

msg::PhotodiodeSample to_msg(const PhotodiodeData& s) {
  msg::PhotodiodeSample m;
  m.rx_station_id(s.rx_station_id);
  m.detector_id(s.detector_id);
  m.tx_station_id(s.tx_station_id);
  m.led_id(s.led_id);
  m.time_s(s.time_s);
  m.rss_w(s.rss_w);
  return m;
}

PhotodiodeData from_msg(const msg::PhotodiodeSample& m) {
  return {m.rx_station_id(), m.detector_id(), m.tx_station_id(), m.led_id(), m.time_s(), m.rss_w()};
}

msg::RelativePose to_msg(const RelativePoseEstimate& p) {
  msg::RelativePose m;
  m.ego_station_id(p.ego_station_id);
  m.neighbour_station_id(p.neighbour_station_id);
  m.time_s(p.time_s);
  m.x_forward_m(p.position_body.x());
  m.y_left_m(p.position_body.y());
  // Clockwise on the wire, (-180, 180].
  m.relative_heading_deg(rad_to_deg(wrap_pi(-p.relative_yaw)));
  m.range_m(std::hypot(p.position_body.x(), p.position_body.y()));  // norm() squares: overflows beyond 1e154 m
  m.bearing_deg(rad_to_deg(wrap_pi(-std::atan2(p.position_body.y(), p.position_body.x()))));
  std::array<double, 4> cov{0.0, 0.0, 0.0, 0.0};
  if (p.covariance) cov = {(*p.covariance)(0, 0), (*p.covariance)(0, 1), (*p.covariance)(1, 0), (*p.covariance)(1, 1)};
  m.covariance(cov);
  m.covariance_available(p.covariance.has_value());
  m.method(p.method);
  m.candidates(static_cast<std::uint32_t>(p.candidates));
  m.status(p.status);
  return m;
}

msg::AbsolutePose to_msg(const AbsolutePoseEstimate& p) {
  msg::AbsolutePose m;
  m.station_id(p.station_id);
  m.time_s(p.time_s);
  m.east_m(p.position.x());
  m.north_m(p.position.y());
  m.covariance({p.covariance(0, 0), p.covariance(0, 1), p.covariance(1, 0), p.covariance(1, 1)});
  m.covariance_available(true);
  m.method(p.method);
  m.lights_used(static_cast<std::uint32_t>(p.lights_used));
  m.status(p.status);
  return m;
}

}  // namespace v2vlp::participants
