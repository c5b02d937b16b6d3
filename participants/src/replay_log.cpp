#include "v2vlp/participants/replay_log.hpp"

#include "v2vlp/localization/angles.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "v2vlp/io/csv.hpp"

namespace v2vlp::participants {

namespace {

constexpr long long kMaxId = 4294967295LL;

std::ifstream open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return in;
}

}  // namespace

ReplayLog read_replay_log(const std::string& dir, const std::vector<VehicleConfig>& fleet) {
  namespace fs = std::filesystem;
  ReplayLog log;
  {
    const std::string path = (fs::path(dir) / "beacons.csv").string();
    std::ifstream in = open(path);
    io::CsvReader csv(in, path);
    const auto c_time = csv.require_column("time_s"), c_station = csv.require_column("station_id"),
               c_heading = csv.require_column("heading_deg"), c_fwd = csv.require_column("disp_forward_m"),
               c_left = csv.require_column("disp_left_m");
    const auto c_hstd = csv.column("heading_std_deg"), c_speed = csv.column("speed_mps"),
               c_yaw_rate = csv.column("yaw_rate_deg_s"), c_dstd = csv.column("disp_std_m");
    std::map<std::uint32_t, bool> seen;
    // The log is the sender's own: each station's odometer is summed from its rows as the sender
    // would (a replay with --drop then loses beacons, not odometry).
    struct Odometer {
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      double variance = 0.0, heading_deg = 0.0;
      std::uint32_t epoch = 0;
    };
    std::map<std::uint32_t, Odometer> odometers;
    io::CsvRow row;
    for (;;) {
      try {
        if (!csv.next(row)) break;
        const auto station = static_cast<std::uint32_t>(csv.integer(row, c_station, 0, kMaxId));
        const VehicleConfig* vehicle = nullptr;
        for (const auto& v : fleet)
          if (v.station_id == station) vehicle = &v;
        if (!vehicle) csv.fail(row, c_station, "station " + std::to_string(station) + " is not in the fleet file");
        const double heading = csv.finite(row, c_heading);
        if (!(heading >= 0.0 && heading < 360.0)) csv.fail(row, c_heading, "must be in [0, 360)");
        const Eigen::Vector2d disp(csv.finite(row, c_fwd), csv.finite(row, c_left));
        double disp_std = csv.optional_finite(row, c_dstd).value_or(0.0);
        if (!seen[station]) disp_std = -1.0;  // the first row of a station has no previous one
        ReplayEvent e;
        e.is_beacon = true;
        e.beacon = make_beacon(*vehicle, csv.finite(row, c_time), heading, disp, disp_std);
        e.time_s = e.beacon.time_s;
        if (auto v = csv.optional_finite(row, c_hstd)) e.beacon.heading_std_deg = *v;
        if (auto v = csv.optional_finite(row, c_speed)) e.beacon.speed_mps = *v;
        if (auto v = csv.optional_finite(row, c_yaw_rate)) e.beacon.yaw_rate_deg_s = *v;
        Odometer& o = odometers[station];
        if (e.beacon.displacement_available()) {
          o.sum += Pose2{Eigen::Vector2d::Zero(), heading_deg_to_yaw(o.heading_deg)}.to_world(disp);
          o.variance += disp_std * disp_std;
        } else {
          ++o.epoch;
          o.sum.setZero();
          o.variance = 0.0;
        }
        o.heading_deg = heading;
        e.beacon.odometer_m = o.sum;
        e.beacon.odometer_variance_m2 = o.variance;
        e.beacon.odometer_epoch = o.epoch;
        seen[station] = true;
        log.events.push_back(std::move(e));
        ++log.beacons;
      } catch (const io::CsvError& err) {
        log.errors.push_back(err.what());
      }
    }
  }
  {
    const std::string path = (fs::path(dir) / "photodiode.csv").string();
    std::ifstream in = open(path);
    io::CsvReader csv(in, path);
    const auto c_time = csv.require_column("time_s"), c_rx = csv.require_column("rx_station_id"),
               c_det = csv.require_column("detector_id"), c_tx = csv.require_column("tx_station_id"),
               c_led = csv.require_column("led_id"), c_rss = csv.require_column("rss_w");
    io::CsvRow row;
    for (;;) {
      try {
        if (!csv.next(row)) break;
        ReplayEvent e;
        e.sample.time_s = csv.finite(row, c_time);
        e.sample.rx_station_id = static_cast<std::uint32_t>(csv.integer(row, c_rx, 0, kMaxId));
        e.sample.detector_id = static_cast<std::uint32_t>(csv.integer(row, c_det, 0, kMaxId));
        e.sample.tx_station_id = static_cast<std::uint32_t>(csv.integer(row, c_tx, 0, kMaxId));
        e.sample.led_id = static_cast<std::uint32_t>(csv.integer(row, c_led, 0, kMaxId));
        e.sample.rss_w = csv.finite(row, c_rss);
        e.time_s = e.sample.time_s;
        log.events.push_back(e);
        ++log.samples;
      } catch (const io::CsvError& err) {
        log.errors.push_back(err.what());
      }
    }
  }
  // Beacons before samples of the same time: a sample at a beacon's time is then matched at once.
  std::stable_sort(log.events.begin(), log.events.end(), [](const ReplayEvent& a, const ReplayEvent& b) {
    return a.time_s < b.time_s || (a.time_s == b.time_s && a.is_beacon && !b.is_beacon);
  });
  return log;
}

}  // namespace v2vlp::participants
