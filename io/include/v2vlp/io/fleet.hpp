#pragma once
// FLEET.json: every vehicle's size and optical sensors as mounted.
//
//   {"vehicles":[{"station_id":1,"length_m":4.5,"width_m":1.8,
//     "emitters":[{"led_id":0,"power_w":2.0,"lambertian_order":1.0,"x_m":-2.25,"y_m":0.0,"boresight_deg":180.0}],
//     "detectors":[{"detector_id":0,"area_m2":1e-4,"gain":1.0,"noise_w":0.0,"fov_deg":80.0,
//                   "x_m":2.25,"y_m":0.0,"boresight_deg":0.0}],
//     "roof":{"detector_id":10,"area_m2":39.7e-6,"gain":2.55,"fov_deg":70.0,"height_m":1.5}}]}
//
// Mounts: x forward, y left from the vehicle centre [m]; boresight in degrees added to the
// vehicle heading (clockwise; tail light 180). length_m and width_m default to 4.5 and 1.8,
// gain to 1 and noise_w to 0; every other field is required. "roof" is optional: an upward
// photodiode at the vehicle centre, height_m above the road, for fixed lights (its detector_id
// distinct from the others). Unknown fields are ignored.
// Errors name the source and the JSON path of the field: "FLEET.json: vehicles[0].emitters[1].power_w: must be > 0".

#include <cstdint>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::io {

class FleetError : public std::runtime_error {
 public:
  FleetError(std::string source, std::string path, std::string reason);
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }  // "" for a document-level error
  const std::string& reason() const { return reason_; }

 private:
  std::string source_, path_, reason_;
};

struct Fleet {
  std::vector<VehicleConfig> vehicles;
  // nullptr when no vehicle has this station id.
  const VehicleConfig* find(std::uint32_t station_id) const;
};

// Throws FleetError on malformed JSON, a missing or invalid field, or duplicate ids.
Fleet read_fleet(std::istream& in, const std::string& source_name);
Fleet read_fleet_file(const std::string& path);

}  // namespace v2vlp::io
