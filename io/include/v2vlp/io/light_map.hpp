#pragma once
// A map of fixed lights (street, tunnel, garage lights) with known positions, for the roof
// photodiodes (seed 001; localization/fixed_lights.hpp):
//
//   {"lights":[{"light_id":2147483648,"x_m":0.0,"y_m":-0.5,"z_m":5.0,
//               "power_w":5.0,"half_power_angle_deg":60.0}]}
//
// Positions in the scenario's world frame (ENU, the SUMO network's x/y) [m], z above the road.
// Every light points straight down. half_power_angle_deg sets the Lambertian order
// (alternatively "lambertian_order"). light_id is the station id the light's modulation
// carries (the tx_station_id of its photodiode samples): it must be an infrastructure id,
// >= kFirstInfrastructureStationId (fixed_lights.hpp), so that it can never be a vehicle's. Unknown fields are
// ignored. Errors name the source and the JSON path: "tunnel.lights.json: lights[3].z_m: missing".

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "v2vlp/localization/fixed_lights.hpp"

namespace v2vlp::io {

class LightMapError : public std::runtime_error {
 public:
  LightMapError(std::string source, std::string path, std::string reason);
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string source_, path_, reason_;
};

struct LightMap {
  std::string source;  // where it was read from
  std::vector<FixedLight> lights;
  const FixedLight* find(std::uint32_t light_id) const;
};

// Throws LightMapError on malformed JSON, a missing or invalid field, or a duplicate id.
LightMap read_light_map(std::istream& in, const std::string& source_name);
LightMap read_light_map_file(const std::string& path);

}  // namespace v2vlp::io
