// The replay log of `v2vlp vehicle --replay DIR`: the input is split at its first line "--" into
// DIR/beacons.csv and DIR/photodiode.csv, read by read_replay_log, and the events are fed to a
// FrameMatcher as the replay does. Bad rows are collected errors; what is kept is valid.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/frame_matcher.hpp"
#include "v2vlp/participants/replay_log.hpp"

namespace {

using namespace v2vlp;

std::vector<VehicleConfig> make_fleet() {
  std::vector<VehicleConfig> fleet;
  for (std::uint32_t id : {1u, 2u}) {
    VehicleConfig v;
    v.station_id = id;
    v.emitters.push_back({0, Emitter{1.0, 4.8}, Eigen::Vector2d(-2.25, 0.7), kPi});
    v.emitters.push_back({1, Emitter{1.0, 4.8}, Eigen::Vector2d(-2.25, -0.7), kPi});
    Detector d;
    d.area_m2 = 39.7e-6;
    d.fov_rad = deg_to_rad(70.0);
    v.detectors.push_back({0, d, Eigen::Vector2d(2.25, 0.0), 0.0});
    fleet.push_back(v);
  }
  return fleet;
}

// One scratch directory per fuzzing process, removed at exit (the name is never freed: the exit
// handler runs after static destructors).
const std::string& scratch_dir() {
  static const std::string* dir = [] {
    auto* pattern = new std::string((std::filesystem::temp_directory_path() / "v2vlp-replay-fuzz-XXXXXX").string());
    if (!mkdtemp(pattern->data())) std::abort();
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(*dir, ec); });
    return pattern;
  }();
  return *dir;
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<VehicleConfig> fleet = make_fleet();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string beacons = text, samples;
  const std::size_t cut = text.find("\n--\n");
  if (cut != std::string::npos) {
    beacons = text.substr(0, cut + 1);
    samples = text.substr(cut + 4);
  }
  const std::string& dir = scratch_dir();
  write(dir + "/beacons.csv", beacons);
  write(dir + "/photodiode.csv", samples);

  participants::ReplayLog log;
  try {
    log = participants::read_replay_log(dir, fleet);
  } catch (const std::runtime_error&) {
    return 0;  // empty file or a required column missing: refused as a whole
  }
  V2VLP_FUZZ_CHECK(log.beacons + log.samples == log.events.size());
  for (const auto& err : log.errors) V2VLP_FUZZ_CHECK(err.rfind(dir, 0) == 0);  // names the file
  double previous = -INFINITY;
  for (const auto& e : log.events) {
    V2VLP_FUZZ_CHECK(std::isfinite(e.time_s) && e.time_s >= previous);
    previous = e.time_s;
    if (e.is_beacon) {
      V2VLP_FUZZ_CHECK(e.beacon.station_id == 1 || e.beacon.station_id == 2);
      V2VLP_FUZZ_CHECK(e.beacon.heading_deg >= 0.0 && e.beacon.heading_deg < 360.0);
      V2VLP_FUZZ_CHECK(e.beacon.displacement_m.allFinite() && std::isfinite(e.beacon.displacement_std_m));
      V2VLP_FUZZ_CHECK(std::isfinite(e.beacon.heading_std_deg) && std::isfinite(e.beacon.speed_mps) &&
                       std::isfinite(e.beacon.yaw_rate_deg_s));
    } else {
      V2VLP_FUZZ_CHECK(std::isfinite(e.sample.rss_w));
    }
  }

  // What the replay does next: match the samples of station 1's photodiode.
  participants::FrameMatcher matcher(fleet[0], {}, {});
  for (const auto& e : log.events) {
    const auto matched = e.is_beacon ? matcher.add_beacon(e.beacon) : matcher.add_sample(e.sample);
    for (const auto& m : matched)
      V2VLP_FUZZ_CHECK(std::isfinite(m.time_s) && m.rss_w > 0.0 && std::isfinite(m.rss_w) &&
                       std::isfinite(m.tx_yaw) && std::isfinite(m.rx_yaw));
  }
  return 0;
}
