#include "v2vlp/sim_bridge/fleets.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::sim_bridge {

const char* to_string(FleetKind fleet) {
  switch (fleet) {
    case FleetKind::single: return "single";
    case FleetKind::multiface: return "multiface";
  }
  return "?";
}

FleetKind parse_fleet_kind(const std::string& name) {
  if (name == "single") return FleetKind::single;
  if (name == "multiface") return FleetKind::multiface;
  throw std::invalid_argument("fleet: expected 'single' or 'multiface', got '" + name + "'");
}

namespace {

MountedEmitter lamp(std::uint32_t id, double power_w, double semi_angle_deg, double x, double y, double boresight) {
  MountedEmitter e;
  e.led_id = id;
  e.emitter.power_w = power_w;
  e.emitter.lambertian_order = Emitter::lambertian_order_from_half_angle(deg_to_rad(semi_angle_deg));
  e.mount = Eigen::Vector2d(x, y);
  e.boresight_rad = boresight;
  e.emitter.validate();
  return e;
}

Detector default_photodiode() {
  using D = SensorDefaults;
  Detector d;
  d.area_m2 = D::kDetectorAreaM2;
  d.fov_rad = deg_to_rad(D::kDetectorFovDeg);
  d.gain = Detector::concentrator_gain(D::kConcentratorIndex, d.fov_rad);
  d.noise_w = 0.0;
  d.validate();
  return d;
}

MountedDetector photodiode(std::uint32_t id, double x, double boresight) {
  MountedDetector d;
  d.detector_id = id;
  d.detector = default_photodiode();
  d.mount = Eigen::Vector2d(x, 0.0);
  d.boresight_rad = boresight;
  d.detector.validate();
  return d;
}

}  // namespace

VehicleConfig default_vehicle_config(FleetKind fleet, const VehicleDescription& vehicle, std::uint32_t station_id) {
  using D = SensorDefaults;
  if (!(vehicle.length_m > 0.0) || !std::isfinite(vehicle.length_m))
    throw std::invalid_argument("vehicle length_m of '" + vehicle.sumo_id + "' must be finite and > 0");
  if (!(vehicle.width_m > 0.0) || !std::isfinite(vehicle.width_m))
    throw std::invalid_argument("vehicle width_m of '" + vehicle.sumo_id + "' must be finite and > 0");
  VehicleConfig c;
  c.station_id = station_id;
  c.length_m = vehicle.length_m;
  c.width_m = vehicle.width_m;
  const double rear = -0.5 * vehicle.length_m, front = 0.5 * vehicle.length_m;
  const double side = vehicle.vehicle_class == "passenger"
                          ? D::kPassengerLightOffsetM
                          : std::max(0.0, 0.5 * vehicle.width_m - D::kOtherClassLightInsetM);
  c.emitters = {
      lamp(0, D::kTailLightPowerW, D::kTailLightSemiAngleDeg, rear, -side, kPi),
      lamp(1, D::kTailLightPowerW, D::kTailLightSemiAngleDeg, rear, side, kPi),
      lamp(2, D::kHeadlightPowerW, D::kHeadlightSemiAngleDeg, front, -side, 0.0),
      lamp(3, D::kHeadlightPowerW, D::kHeadlightSemiAngleDeg, front, side, 0.0),
  };
  const double face = deg_to_rad(D::kMultifaceBoresightDeg);
  if (fleet == FleetKind::single) {
    c.detectors = {photodiode(0, front, 0.0), photodiode(1, rear, kPi)};
  } else {
    // Faces at -35, 0, +35 deg about each axis (front: 0, rear: pi), in increasing yaw.
    c.detectors = {photodiode(0, front, -face), photodiode(1, front, 0.0), photodiode(2, front, face),
                   photodiode(3, rear, kPi - face), photodiode(4, rear, kPi), photodiode(5, rear, wrap_pi(kPi + face))};
  }
  if (vehicle.vehicle_class == "passenger") c.roof = RoofDetector{D::kRoofDetectorId, default_photodiode(), D::kRoofHeightM};
  return c;
}

}  // namespace v2vlp::sim_bridge
