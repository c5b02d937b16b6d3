#pragma once
// Writes a bridge run in the replay format of `v2vlp vehicle --replay DIR` (issue 3):
//   DIR/beacons.csv     time_s,station_id,heading_deg,disp_forward_m,disp_left_m
//   DIR/photodiode.csv  time_s,rx_station_id,detector_id,tx_station_id,led_id,rss_w
//   DIR/truth.csv       time_s,station_id,east_m,north_m,heading_deg
//   DIR/gnss.csv        time_s,station_id,east_m,north_m   (simulated GNSS fixes, gnss_diff baseline)
//   DIR/stations.csv    station_id,sumo_id,vehicle_type,vehicle_class,appeared_s,disappeared_s
//   DIR/fleet.json      every station's LEDs and photodiodes (FLEET.json format)
// A beacon whose displacement is unavailable is written with zero displacement.

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "v2vlp/sim_bridge/bridge.hpp"

namespace v2vlp::sim_bridge {

// FLEET.json text for these vehicles: {"vehicles":[{"station_id":..,"length_m":..,
// "width_m":..,"emitters":[..],"detectors":[..]}]}. Boresights in degrees added to the
// heading (clockwise): boresight_deg = -(yaw offset in degrees), tail light 180.
std::string fleet_json(const std::vector<VehicleConfig>& vehicles);
// Boresight yaw offset [rad, CCW] <-> FLEET.json boresight_deg [deg added to the heading, CW],
// in [0, 360) (the range of the DDS wire conversion).
double boresight_yaw_to_deg(double boresight_rad);
double boresight_deg_to_yaw(double boresight_deg);

class CsvSink final : public BridgeSink {
 public:
  // Creates DIR (and parents) and opens the files. Throws std::runtime_error naming the file.
  explicit CsvSink(const std::string& dir);
  ~CsvSink() override;  // finish()es if not done
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;

  void on_vehicle_appeared(const VehicleAppeared& e) override;
  void on_vehicle_disappeared(const VehicleDisappeared& e) override;
  void on_beacon(const Beacon& b) override;
  void on_photodiode_sample(const PhotodiodeSample& s) override;
  void on_ground_truth(const GroundTruth& g) override;
  void on_gnss_fix(const GnssFix& f) override;

  // Flushes and closes the CSV files and writes stations.csv and fleet.json. Throws
  // std::runtime_error naming the file on a write error.
  void finish();
  const std::string& dir() const { return dir_; }

 private:
  struct File {
    std::string path;
    std::FILE* f = nullptr;
  };
  void open(File& file, const char* name, const char* header);
  void close(File& file);
  std::string dir_;
  File beacons_, photodiode_, truth_, gnss_;
  struct Station {
    VehicleAppeared appeared;
    double disappeared_s = -1.0;
  };
  std::map<std::uint32_t, Station> stations_;
  bool finished_ = false;
};

}  // namespace v2vlp::sim_bridge
