#pragma once
// Which LEDs each photodiode sees, and how much light: range, both angular limits, line of
// sight against every other vehicle's footprint, then the shared channel model (channel.hpp)
// with optional rain/fog attenuation, and the shot + thermal noise model (noise.hpp).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "v2vlp/localization/fixed_lights.hpp"
#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::sim_bridge {

enum class Lighting { night, day };
const char* to_string(Lighting lighting);
Lighting parse_lighting(const std::string& name);  // "night" | "day", else std::invalid_argument

struct OpticsConfig {
  double max_range_m = 50.0;           // LED-photodiode distance beyond which no sample is made
  double attenuation_db_per_m = 0.0;   // rain/fog extinction, >= 0 (0: clear air)
  Lighting lighting = Lighting::night;
  bool noise = true;                   // false: noiseless readings (tests, CRLB studies)
  double responsivity_a_per_w = 0.5;   // of every photodiode (issue 6 defaults)
  double bandwidth_hz = 10e6;
  int averaged_symbols = 12;           // preamble HIGH symbols averaged per RSS value
  // A receiver reports a link only when it decodes the LED's identity: 10 dB of electrical SNR
  // per symbol for on-off keying (bit error rate ~1e-3), i.e. a noiseless light power of
  // sqrt(10) x sqrt(averaged_symbols) ~ 11 reading sigmas. Weaker links make no sample: their
  // readings would be mostly noise, and a receiver that kept only the positive ones (as any
  // RSS > 0 check does) would bias every fit. 0: every geometric link (noiseless studies).
  double min_reading_snr = 10.95;
  void validate() const;               // throws std::invalid_argument naming the field
};

// A vehicle at one instant, as the optics see it.
struct PlacedVehicle {
  const VehicleConfig* config = nullptr;  // station id, size, emitters, detectors
  Pose2 pose;                             // vehicle centre, world frame
};

struct VisibleLink {
  std::uint32_t rx_station_id = 0, detector_id = 0, tx_station_id = 0, led_id = 0;
  double distance_m = 0.0;
  double power_w = 0.0;  // noiseless received power: channel model times attenuation
};

struct OpticsCounters {
  std::uint64_t candidate_links = 0;  // (emitter, detector) pairs of vehicles the grid paired
  std::uint64_t out_of_range = 0;
  std::uint64_t outside_angles = 0;   // irradiance >= 90 deg or incidence >= FoV
  std::uint64_t occluded = 0;         // line of sight crosses another vehicle's footprint
  std::uint64_t below_decode_snr = 0;  // too little light to decode the LED's identity
  std::uint64_t visible = 0;
  std::uint64_t fixed_light_links = 0;  // roof photodiode <- fixed light links made (also in visible)
};

class Optics {
 public:
  explicit Optics(const OpticsConfig& config);  // throws std::invalid_argument
  const OpticsConfig& config() const { return config_; }
  // The receiver noise every reading is drawn with (the lighting's background, the config's
  // responsivity, bandwidth and averaging): what a receiver should weight them with.
  const ShotThermalParams& noise_params() const { return noise_params_; }

  // Every visible link among the vehicles, sorted by (rx, detector, tx, led). Vehicles are
  // paired through a uniform grid; occluders are looked up in the same grid.
  std::vector<VisibleLink> visible_links(const std::vector<PlacedVehicle>& vehicles);
  // Every fixed light overhead that a vehicle's roof photodiode sees (tx_station_id: the light's
  // id, led_id 0), by the shared model (fixed_light_power), with the same range, extinction and
  // decode threshold as the links between vehicles. Vehicles do not occlude lights overhead.
  std::vector<VisibleLink> fixed_light_links(const std::vector<PlacedVehicle>& vehicles,
                                             const std::vector<FixedLight>& lights);
  // A noisy reading of a link's power at a detector of that area (identity when noise is off).
  double reading_w(double power_w, double detector_area_m2, Rng& rng);
  // The reading's standard deviation [W].
  double reading_sigma_w(double power_w, double detector_area_m2);

  const OpticsCounters& counters() const { return counters_; }

 private:
  const ShotThermalNoise& noise_for(double detector_area_m2);
  OpticsConfig config_;
  ShotThermalParams noise_params_;
  std::map<double, ShotThermalNoise> noise_by_area_;
  OpticsCounters counters_;
};

}  // namespace v2vlp::sim_bridge
