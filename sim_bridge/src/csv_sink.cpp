#include "v2vlp/sim_bridge/csv_sink.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {

double boresight_yaw_to_deg(double boresight_rad) {
  // FLEET.json adds the boresight to the heading (clockwise): the opposite sign of a yaw offset.
  return wrap_360(-rad_to_deg(boresight_rad)) + 0.0;  // + 0.0: no "-0" in the file
}

double boresight_deg_to_yaw(double boresight_deg) { return wrap_pi(-deg_to_rad(boresight_deg)); }

std::string fleet_json(const std::vector<VehicleConfig>& vehicles) {
  nlohmann::ordered_json root;
  root["vehicles"] = nlohmann::ordered_json::array();
  for (const VehicleConfig& v : vehicles) {
    nlohmann::ordered_json j;
    j["station_id"] = v.station_id;
    j["length_m"] = v.length_m;
    j["width_m"] = v.width_m;
    j["emitters"] = nlohmann::ordered_json::array();
    for (const MountedEmitter& e : v.emitters)
      j["emitters"].push_back({{"led_id", e.led_id},
                               {"power_w", e.emitter.power_w},
                               {"lambertian_order", e.emitter.lambertian_order},
                               {"x_m", e.mount.x()},
                               {"y_m", e.mount.y()},
                               {"boresight_deg", boresight_yaw_to_deg(e.boresight_rad)}});
    j["detectors"] = nlohmann::ordered_json::array();
    for (const MountedDetector& d : v.detectors)
      j["detectors"].push_back({{"detector_id", d.detector_id},
                                {"area_m2", d.detector.area_m2},
                                {"gain", d.detector.gain},
                                {"noise_w", d.detector.noise_w},
                                {"fov_deg", rad_to_deg(d.detector.fov_rad)},
                                {"x_m", d.mount.x()},
                                {"y_m", d.mount.y()},
                                {"boresight_deg", boresight_yaw_to_deg(d.boresight_rad)}});
    if (v.roof)
      j["roof"] = {{"detector_id", v.roof->detector_id},
                   {"area_m2", v.roof->detector.area_m2},
                   {"gain", v.roof->detector.gain},
                   {"noise_w", v.roof->detector.noise_w},
                   {"fov_deg", rad_to_deg(v.roof->detector.fov_rad)},
                   {"height_m", v.roof->height_m}};
    root["vehicles"].push_back(std::move(j));
  }
  return root.dump(2) + "\n";
}

CsvSink::CsvSink(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("csv sink: cannot create directory '" + dir_ + "': " + ec.message());
  open(beacons_, "beacons.csv", "time_s,station_id,heading_deg,disp_forward_m,disp_left_m,heading_std_deg,disp_std_m");
  open(photodiode_, "photodiode.csv", "time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w");
  open(truth_, "truth.csv", "time_s,station_id,east_m,north_m,heading_deg");
  open(gnss_, "gnss.csv", "time_s,station_id,east_m,north_m");
}

CsvSink::~CsvSink() {
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; call finish() to see write errors.
  }
}

void CsvSink::open(File& file, const char* name, const char* header) {
  file.path = (std::filesystem::path(dir_) / name).string();
  file.f = std::fopen(file.path.c_str(), "w");
  if (file.f == nullptr) throw std::runtime_error("csv sink: cannot open '" + file.path + "': " + std::strerror(errno));
  std::fprintf(file.f, "%s\n", header);
}

void CsvSink::close(File& file) {
  if (file.f == nullptr) return;
  const bool bad = std::ferror(file.f) != 0;
  const bool close_failed = std::fclose(file.f) != 0;
  file.f = nullptr;
  if (bad || close_failed) throw std::runtime_error("csv sink: write error on '" + file.path + "'");
}

void CsvSink::on_vehicle_appeared(const VehicleAppeared& e) { stations_[e.station_id].appeared = e; }

void CsvSink::on_vehicle_disappeared(const VehicleDisappeared& e) {
  auto it = stations_.find(e.station_id);
  if (it != stations_.end()) it->second.disappeared_s = e.time_s;
}

// Times to the microsecond (the bridge's ticks are multiples of 10 ms); values with 10
// significant digits (beyond every noise model's resolution). The declared uncertainties go along,
// so that a replay weights the odometry as the live run did; disp_std_m -1: no displacement.
void CsvSink::on_beacon(const Beacon& b) {
  if (beacons_.f == nullptr) return;
  std::fprintf(beacons_.f, "%.6f,%u,%.10g,%.10g,%.10g,%.10g,%.10g\n", b.time_s, b.station_id, b.heading_deg,
               b.displacement_valid ? b.disp_forward_m : 0.0, b.displacement_valid ? b.disp_left_m : 0.0,
               b.heading_sigma_deg, b.displacement_valid ? b.disp_sigma_m : -1.0);
}

void CsvSink::on_photodiode_sample(const PhotodiodeSample& s) {
  if (photodiode_.f == nullptr) return;
  std::fprintf(photodiode_.f, "%.6f,%u,%u,%u,%u,%.10g\n", s.time_s, s.rx_station_id, s.detector_id, s.tx_station_id,
               s.led_id, s.rss_w);
}

void CsvSink::on_ground_truth(const GroundTruth& g) {
  if (truth_.f == nullptr) return;
  std::fprintf(truth_.f, "%.6f,%u,%.10g,%.10g,%.10g\n", g.time_s, g.station_id, g.pose.position.x(),
               g.pose.position.y(), g.heading_deg);
}

void CsvSink::on_gnss_fix(const GnssFix& f) {
  if (gnss_.f == nullptr) return;
  std::fprintf(gnss_.f, "%.6f,%u,%.10g,%.10g\n", f.time_s, f.station_id, f.east_m, f.north_m);
}

void CsvSink::finish() {
  if (finished_) return;
  finished_ = true;
  close(beacons_);
  close(photodiode_);
  close(truth_);
  close(gnss_);
  const std::string stations_path = (std::filesystem::path(dir_) / "stations.csv").string();
  std::ofstream st(stations_path);
  st << "station_id,sumo_id,vehicle_type,vehicle_class,appeared_s,disappeared_s\n";
  std::vector<VehicleConfig> configs;
  for (const auto& [id, s] : stations_) {
    st << id << ',' << s.appeared.description.sumo_id << ',' << s.appeared.description.type_id << ','
       << s.appeared.description.vehicle_class << ',' << s.appeared.time_s << ',';
    if (s.disappeared_s >= 0.0) st << s.disappeared_s;  // empty: still driving at the end
    st << '\n';
    configs.push_back(s.appeared.config);
  }
  st.close();
  if (!st) throw std::runtime_error("csv sink: write error on '" + stations_path + "'");
  const std::string fleet_path = (std::filesystem::path(dir_) / "fleet.json").string();
  std::ofstream fl(fleet_path);
  fl << fleet_json(configs);
  fl.close();
  if (!fl) throw std::runtime_error("csv sink: write error on '" + fleet_path + "'");
}

}  // namespace v2vlp::sim_bridge
