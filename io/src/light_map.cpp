#include "v2vlp/io/light_map.hpp"

#include <fstream>
#include <set>

#include "json_reader.hpp"
#include "v2vlp/localization/angles.hpp"

namespace v2vlp::io {

LightMapError::LightMapError(std::string source, std::string path, std::string reason)
    : std::runtime_error(source + ": " + (path.empty() ? std::string() : path + ": ") + reason),
      source_(std::move(source)),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

const FixedLight* LightMap::find(std::uint32_t light_id) const {
  for (const auto& l : lights)
    if (l.light_id == light_id) return &l;
  return nullptr;
}

LightMap read_light_map(std::istream& in, const std::string& source_name) {
  using json = nlohmann::json;
  const JsonReader<LightMapError> r(source_name);
  const json doc = r.parse_object(in, "a \"lights\" array");
  const json& jl = r.array(doc, "", "lights");
  LightMap map;
  map.source = source_name;
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < jl.size(); ++i) {
    const std::string p = json_index("lights", i);
    if (!jl[i].is_object()) r.fail(p, "must be an object");
    FixedLight l;
    l.light_id = r.id(jl[i], p, "light_id");
    if (l.light_id < kFirstInfrastructureStationId)
      r.fail(p + ".light_id", "must be an infrastructure station id, >= " + std::to_string(kFirstInfrastructureStationId));
    if (!ids.insert(l.light_id).second) r.fail(p + ".light_id", "duplicate light id " + std::to_string(l.light_id));
    l.position = {r.number(jl[i], p, "x_m"), r.number(jl[i], p, "y_m"), r.number(jl[i], p, "z_m")};
    if (!(l.position.z() > 0.0)) r.fail(p + ".z_m", "must be > 0 (above the road)");
    l.emitter.power_w = r.positive(jl[i], p, "power_w");
    const bool has_angle = jl[i].contains("half_power_angle_deg"), has_order = jl[i].contains("lambertian_order");
    if (has_angle == has_order) r.fail(p, "needs exactly one of half_power_angle_deg and lambertian_order");
    if (has_angle) {
      const double a = r.number(jl[i], p, "half_power_angle_deg");
      if (!(a > 0.0 && a < 90.0)) r.fail(p + ".half_power_angle_deg", "must be in (0, 90)");
      l.emitter.lambertian_order = Emitter::lambertian_order_from_half_angle(deg_to_rad(a));
    } else {
      l.emitter.lambertian_order = r.positive(jl[i], p, "lambertian_order");
    }
    map.lights.push_back(l);
  }
  return map;
}

LightMap read_light_map_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LightMapError(path, "", "cannot open the file");
  return read_light_map(in, path);
}

}  // namespace v2vlp::io
