#pragma once
// Absolute positioning from fixed lights with known positions (seed 001): street, tunnel or
// garage lights pointing straight down, seen by an upward-facing roof photodiode. The same
// channel model as everywhere else: with the light at height H above the detector and d the
// distance, irradiance and incidence angles are both acos(H / d).
//
// The start is seed 001's linear least-squares trilateration (its appendix, generalised to n
// lights and any Lambertian order: horizontal ranges from the readings, then A x = b against
// the first light); the fix is the noise-weighted nonlinear fit of the readings themselves.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp {

// Station ids from here up belong to infrastructure: a fixed light's id is the station id its
// modulation carries, and vehicles count below it, so that the two can never be confused.
constexpr std::uint32_t kFirstInfrastructureStationId = 0x80000000u;

struct FixedLight {
  std::uint32_t light_id = 0;  // the station id the light carries (>= kFirstInfrastructureStationId in a map)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world ENU [m]; the light points down (-z)
  Emitter emitter;
};

struct FixedLightReading {
  std::uint32_t light_id = 0;
  double rss_w = 0.0;
};

// Noiseless reading of one light at an upward detector (roof) at height detector_height_m whose
// horizontal position is xy; nullopt when the light is outside the detector's field of view or
// not above it. The one model of these readings: the locator fits it, simulators draw from it.
std::optional<double> fixed_light_power(const FixedLight& light, const Detector& roof, double detector_height_m,
                                        const Eigen::Vector2d& xy);

// Linear least squares for the point whose horizontal distances to the anchors are `ranges`
// (seed 001 Eqs. 10-13 with every light against the first). nullopt with fewer than three
// anchors or when they are collinear (a single row of tunnel lights: the mirror image across
// the row fits as well).
std::optional<Eigen::Vector2d> trilaterate_linear(const std::vector<Eigen::Vector2d>& anchors,
                                                  const std::vector<double>& ranges);

class FixedLightLocator {
 public:
  struct Options {
    int max_function_evaluations = 200;
  };
  enum class Status { ok, degenerate, not_converged, no_observations };
  struct Result {
    Status status = Status::no_observations;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  // the detector's horizontal position
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
    Eigen::Vector2d linear_start = Eigen::Vector2d::Zero();  // seed 001's estimate
    int lights_used = 0;
    double chi2 = 0.0;
    std::string message;
  };

  // roof: the upward detector, at detector_height_m above the ground plane, with the noise
  // model that weights its readings. Throws std::invalid_argument on an invalid detector or
  // light, a duplicate light id, or a light not above the detector.
  FixedLightLocator(std::vector<FixedLight> lights, const Detector& roof, double detector_height_m,
                    const ShotThermalParams& noise);
  FixedLightLocator(std::vector<FixedLight> lights, const Detector& roof, double detector_height_m,
                    const ShotThermalParams& noise, const Options& options);

  Result locate(const std::vector<FixedLightReading>& readings) const;
  // Noiseless reading of one light at a horizontal detector position; nullopt when the light is
  // outside the detector's field of view. Exposed so that simulators share this model.
  std::optional<double> predict(const FixedLight& light, const Eigen::Vector2d& position) const;
  const FixedLight* find(std::uint32_t light_id) const;
  const std::vector<FixedLight>& lights() const { return lights_; }

 private:
  std::vector<FixedLight> lights_;
  std::unordered_map<std::uint32_t, std::size_t> index_;  // light_id -> lights_ (found per reading)
  Detector roof_;
  double height_;
  ShotThermalNoise noise_;
  Options options_;
};

const char* to_string(FixedLightLocator::Status status);

}  // namespace v2vlp
