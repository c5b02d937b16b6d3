#pragma once
// A roof photodiode under a grid of fixed lights, for the FixedLightTracker and service tests.
#include <vector>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/fixed_lights.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/participants/frame_matcher.hpp"

namespace v2vlp::test {

constexpr std::uint32_t kEgo = 7, kRoof = 10;
constexpr double kRoofHeightM = 1.5;

inline v2vlp::VehicleConfig ego_with_roof() {
  v2vlp::VehicleConfig v;
  v.station_id = kEgo;
  RoofDetector r;
  r.detector_id = kRoof;
  r.detector.area_m2 = 39.7e-6;
  r.detector.fov_rad = 70.0 * kPi / 180.0;
  r.detector.gain = Detector::concentrator_gain(1.5, r.detector.fov_rad);
  r.height_m = kRoofHeightM;
  v.roof = r;
  return v;
}

// A garage bay: a 4 x 4 grid of lights 4 m apart, 3.5 m up (2 m above the roof).
inline std::vector<v2vlp::FixedLight> grid_of_lights() {
  std::vector<v2vlp::FixedLight> lights;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      FixedLight l;
      l.light_id = kFirstInfrastructureStationId + static_cast<std::uint32_t>(4 * i + j);
      l.position = Eigen::Vector3d(4.0 * i, 4.0 * j, 3.5);
      l.emitter.power_w = 5.0;
      l.emitter.lambertian_order = 1.0;
      lights.push_back(l);
    }
  return lights;
}

// The roof's noiseless readings of every light it sees at xy, stamped t.
inline std::vector<participants::PhotodiodeData> readings_at(const Eigen::Vector2d& xy, double t, const std::vector<v2vlp::FixedLight>& lights) {
  const RoofDetector roof = *ego_with_roof().roof;
  std::vector<participants::PhotodiodeData> out;
  for (const auto& l : lights)
    if (auto p = fixed_light_power(l, roof.detector, roof.height_m, xy)) out.push_back({kEgo, kRoof, l.light_id, 0, t, *p});
  return out;
}

}  // namespace v2vlp::test
