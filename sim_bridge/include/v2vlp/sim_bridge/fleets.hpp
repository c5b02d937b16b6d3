#pragma once
// Default optical sensors per fleet and SUMO vehicle class (issue 6, "Default sensors"):
//  - passenger car: two tail lights at the rear corners (y = +-0.7 m), 1 W optical each,
//    half-power semi-angle 30 deg; two headlights at the front corners, 2 W, semi-angle 20 deg;
//  - fleet `single`: one photodiode at the front centre and one at the rear centre;
//  - fleet `multiface`: three photodiodes at each of those places, boresights -35, 0, +35 deg;
//  - every photodiode 39.7 mm^2, field of view 70 deg, concentrator of refractive index 1.5
//    (its responsivity, 0.5 A/W, belongs to the noise model: kResponsivityAPerW).

#include <cstdint>
#include <string>
#include <vector>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::sim_bridge {

enum class FleetKind { single, multiface };

const char* to_string(FleetKind fleet);
// "single" or "multiface"; throws std::invalid_argument naming `fleet` otherwise.
FleetKind parse_fleet_kind(const std::string& name);

struct SensorDefaults {
  static constexpr double kTailLightPowerW = 1.0;
  static constexpr double kTailLightSemiAngleDeg = 30.0;
  static constexpr double kHeadlightPowerW = 2.0;
  static constexpr double kHeadlightSemiAngleDeg = 20.0;
  static constexpr double kPassengerLightOffsetM = 0.7;  // |y| of the corner lights
  static constexpr double kDetectorAreaM2 = 39.7e-6;
  static constexpr double kDetectorFovDeg = 70.0;
  static constexpr double kConcentratorIndex = 1.5;
  static constexpr double kResponsivityAPerW = 0.5;
  static constexpr double kMultifaceBoresightDeg = 35.0;  // faces at -35, 0, +35 deg
  // Light inset from the side of vehicles other than passenger cars (no source gives their
  // lamp positions; the passenger car's 0.7 m on a 1.8 m body is a 0.2 m inset).
  static constexpr double kOtherClassLightInsetM = 0.2;
  // Roof photodiode for fixed lights overhead (seed 001's receiver looks straight up): the
  // same photodiode, at the centre of a passenger car's roof. 1.5 m: a typical saloon's height
  // (1.4-1.5 m). Vehicles of other classes carry none (SUMO gives no height to place it).
  static constexpr std::uint32_t kRoofDetectorId = 10;
  static constexpr double kRoofHeightM = 1.5;
};

// SUMO's description of one vehicle, fixed while it drives.
struct VehicleDescription {
  std::string sumo_id;
  std::string type_id;        // SUMO vType id
  std::string vehicle_class;  // SUMO vClass, e.g. "passenger"
  double length_m = 4.5;
  double width_m = 1.8;
};

// The mounted LEDs and photodiodes of one vehicle of a fleet. LED ids: 0, 1 tail lights
// (right, left), 2, 3 headlights (right, left). Detector ids: front faces first (0 or 0..2,
// boresights in increasing yaw order, i.e. right to left), then the rear faces.
// Mounts sit on the vehicle outline: x = +-length/2. Passenger cars of both fleets also carry the
// roof photodiode (kRoofDetectorId). Throws std::invalid_argument on a
// non-positive or non-finite length or width.
VehicleConfig default_vehicle_config(FleetKind fleet, const VehicleDescription& vehicle, std::uint32_t station_id);

}  // namespace v2vlp::sim_bridge
