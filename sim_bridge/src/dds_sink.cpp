#include "v2vlp/sim_bridge/dds_sink.hpp"

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {

DdsSink::DdsSink(eprosima::fastdds::dds::DomainParticipant& participant)
    // The readers filter the samples for their receiver, not this writer: with one reader per
    // vehicle, writer-side filtering made every sample a pass over all of them (README, Scale).
    : beacons_(participant),
      photodiodes_(participant, participants::profile::photodiode_writer, /*filter_for_readers=*/false),
      truth_(participant),
      stations_(participant) {}

void DdsSink::on_vehicle_appeared(const VehicleAppeared& e) {
  emitters_[e.station_id] = e.config.emitters;
  participants::StationInfoData d;
  d.station_id = e.station_id;
  d.sumo_id = e.description.sumo_id;
  d.vehicle_type = e.description.type_id;
  d.vehicle_class = e.description.vehicle_class;
  d.length_m = e.description.length_m;
  d.width_m = e.description.width_m;
  if (!stations_.publish(d)) ++rejected_.stations;
}

void DdsSink::on_vehicle_disappeared(const VehicleDisappeared& e) {
  // Its readers drop the station at once instead of waiting for their history to expire.
  if (!beacons_.dispose(e.station_id)) ++rejected_.beacons;
  if (!truth_.dispose(e.station_id)) ++rejected_.truth;
  if (!stations_.dispose(e.station_id)) ++rejected_.stations;
  emitters_.erase(e.station_id);
}

participants::BeaconData DdsSink::to_beacon_data(const Beacon& b, const std::vector<MountedEmitter>& emitters) {
  participants::BeaconData d;
  d.station_id = b.station_id;
  d.time_s = b.time_s;
  d.heading_deg = b.heading_deg;
  d.heading_std_deg = b.heading_sigma_deg;
  d.speed_mps = b.speed_mps;
  d.yaw_rate_deg_s = rad_to_deg(b.yaw_rate_rad_s);  // CAM: positive turning left, as our yaw rate
  if (b.displacement_valid) {
    d.displacement_m = Eigen::Vector2d(b.disp_forward_m, b.disp_left_m);
    d.displacement_std_m = b.disp_sigma_m;
    d.odometer_m = b.odometer_m;
    d.odometer_variance_m2 = b.odometer_variance_m2;
  } else {  // the defaults: zero displacement, std < 0 = unavailable; the odometer's epoch begins
    d.odometer_variance_m2 = 0.0;
  }
  d.odometer_epoch = b.odometer_epoch;
  d.length_m = b.length_m;
  d.width_m = b.width_m;
  d.emitters = emitters;
  return d;
}

void DdsSink::on_beacon(const Beacon& b) {
  const auto it = emitters_.find(b.station_id);
  static const std::vector<MountedEmitter> none;
  if (!beacons_.publish(to_beacon_data(b, it != emitters_.end() ? it->second : none))) ++rejected_.beacons;
}

void DdsSink::on_photodiode_sample(const PhotodiodeSample& s) {
  participants::PhotodiodeData d;
  d.rx_station_id = s.rx_station_id;
  d.detector_id = s.detector_id;
  d.tx_station_id = s.tx_station_id;
  d.led_id = s.led_id;
  d.time_s = s.time_s;
  d.rss_w = s.rss_w;
  if (!photodiodes_.publish(d)) ++rejected_.samples;
}

void DdsSink::on_ground_truth(const GroundTruth& g) {
  participants::GroundTruthData d;
  d.station_id = g.station_id;
  d.time_s = g.time_s;
  d.x_m = g.pose.position.x();
  d.y_m = g.pose.position.y();
  d.heading_deg = g.heading_deg;
  if (!truth_.publish(d)) ++rejected_.truth;
}

}  // namespace v2vlp::sim_bridge
