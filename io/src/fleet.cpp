#include "v2vlp/io/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "json_reader.hpp"
#include "v2vlp/localization/angles.hpp"

namespace v2vlp::io {

using nlohmann::json;

FleetError::FleetError(std::string source, std::string path, std::string reason)
    : std::runtime_error(source + ": " + (path.empty() ? std::string() : path + ": ") + reason),
      source_(std::move(source)),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

const VehicleConfig* Fleet::find(std::uint32_t station_id) const {
  for (const auto& v : vehicles)
    if (v.station_id == station_id) return &v;
  return nullptr;
}

namespace {
using Reader = JsonReader<FleetError>;
std::string at(const std::string& path, std::size_t i) { return json_index(path, i); }
}  // namespace

Fleet read_fleet(std::istream& in, const std::string& source_name) {
  const Reader r(source_name);
  const json doc = r.parse_object(in, "a \"vehicles\" array");
  auto vit = doc.find("vehicles");
  if (vit == doc.end()) r.fail("vehicles", "missing");
  if (!vit->is_array()) r.fail("vehicles", "must be an array");

  Fleet fleet;
  std::set<std::uint32_t> stations;
  for (std::size_t i = 0; i < vit->size(); ++i) {
    const json& jv = (*vit)[i];
    const std::string vp = at("vehicles", i);
    if (!jv.is_object()) r.fail(vp, "must be an object");
    VehicleConfig v;
    v.station_id = r.id(jv, vp, "station_id");
    if (!stations.insert(v.station_id).second)
      r.fail(vp + ".station_id", "duplicate station id " + std::to_string(v.station_id));
    v.length_m = r.number_or(jv, vp, "length_m", v.length_m);
    if (!(v.length_m > 0.0)) r.fail(vp + ".length_m", "must be > 0");
    v.width_m = r.number_or(jv, vp, "width_m", v.width_m);
    if (!(v.width_m > 0.0)) r.fail(vp + ".width_m", "must be > 0");

    const json& je = r.array(jv, vp, "emitters");
    std::set<std::uint32_t> leds;
    for (std::size_t k = 0; k < je.size(); ++k) {
      const std::string ep = at(vp + ".emitters", k);
      if (!je[k].is_object()) r.fail(ep, "must be an object");
      MountedEmitter e;
      e.led_id = r.id(je[k], ep, "led_id");
      if (!leds.insert(e.led_id).second) r.fail(ep + ".led_id", "duplicate led id " + std::to_string(e.led_id));
      e.emitter.power_w = r.positive(je[k], ep, "power_w");
      e.emitter.lambertian_order = r.positive(je[k], ep, "lambertian_order");
      e.mount = {r.number(je[k], ep, "x_m"), r.number(je[k], ep, "y_m")};
      // Degrees added to the heading (clockwise) -> yaw offset (counter-clockwise).
      e.boresight_rad = wrap_pi(-deg_to_rad(r.number(je[k], ep, "boresight_deg")));
      v.emitters.push_back(e);
    }

    const json& jd = r.array(jv, vp, "detectors");
    std::set<std::uint32_t> detectors;
    for (std::size_t k = 0; k < jd.size(); ++k) {
      const std::string dp = at(vp + ".detectors", k);
      if (!jd[k].is_object()) r.fail(dp, "must be an object");
      MountedDetector d;
      d.detector_id = r.id(jd[k], dp, "detector_id");
      if (!detectors.insert(d.detector_id).second)
        r.fail(dp + ".detector_id", "duplicate detector id " + std::to_string(d.detector_id));
      d.detector.area_m2 = r.positive(jd[k], dp, "area_m2");
      d.detector.gain = r.number_or(jd[k], dp, "gain", 1.0);
      if (!(d.detector.gain > 0.0)) r.fail(dp + ".gain", "must be > 0");
      d.detector.noise_w = r.number_or(jd[k], dp, "noise_w", 0.0);
      const double fov_deg = r.number(jd[k], dp, "fov_deg");
      if (!(fov_deg > 0.0 && fov_deg <= 90.0)) r.fail(dp + ".fov_deg", "must be in (0, 90]");
      d.detector.fov_rad = std::min(deg_to_rad(fov_deg), kPi / 2.0);  // 90 deg exactly, not one ulp above
      d.mount = {r.number(jd[k], dp, "x_m"), r.number(jd[k], dp, "y_m")};
      d.boresight_rad = wrap_pi(-deg_to_rad(r.number(jd[k], dp, "boresight_deg")));
      v.detectors.push_back(d);
    }

    if (auto jr = jv.find("roof"); jr != jv.end() && !jr->is_null()) {
      const std::string rp = vp + ".roof";
      if (!jr->is_object()) r.fail(rp, "must be an object");
      RoofDetector roof;
      roof.detector_id = r.id(*jr, rp, "detector_id");
      if (detectors.count(roof.detector_id))
        r.fail(rp + ".detector_id", "duplicate detector id " + std::to_string(roof.detector_id));
      roof.detector.area_m2 = r.positive(*jr, rp, "area_m2");
      roof.detector.gain = r.number_or(*jr, rp, "gain", 1.0);
      if (!(roof.detector.gain > 0.0)) r.fail(rp + ".gain", "must be > 0");
      roof.detector.noise_w = r.number_or(*jr, rp, "noise_w", 0.0);
      const double fov_deg = r.number(*jr, rp, "fov_deg");
      if (!(fov_deg > 0.0 && fov_deg <= 90.0)) r.fail(rp + ".fov_deg", "must be in (0, 90]");
      roof.detector.fov_rad = std::min(deg_to_rad(fov_deg), kPi / 2.0);
      roof.height_m = r.number(*jr, rp, "height_m");
      if (!(roof.height_m >= 0.0)) r.fail(rp + ".height_m", "must be >= 0");
      v.roof = roof;
    }
    fleet.vehicles.push_back(std::move(v));
  }
  return fleet;
}

Fleet read_fleet_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FleetError(path, "", "cannot open the file");
  return read_fleet(in, path);
}

}  // namespace v2vlp::io
