#pragma once
// The co-simulation core: steps SUMO, plays every vehicle's compass, odometry, LEDs and
// photodiodes, and hands plain structs to sinks (a DDS publisher, a CSV writer, a test).
// It owns simulated time: every event carries the simulation time it describes.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/localization/noise.hpp"
#include "v2vlp/localization/vehicle.hpp"
#include "v2vlp/sim_bridge/fleets.hpp"
#include "v2vlp/sim_bridge/gnss.hpp"
#include "v2vlp/sim_bridge/optics.hpp"
#include "v2vlp/sim_bridge/traffic.hpp"

namespace v2vlp::sim_bridge {

// A vehicle entered the network: a new station (DDS: a new instance; the id mapping).
struct VehicleAppeared {
  double time_s = 0.0;
  std::uint32_t station_id = 0;
  VehicleDescription description;  // SUMO id, type, class, size
  VehicleConfig config;            // its LEDs and photodiodes
};

enum class DisappearReason { arrived, vanished };  // vanished: left without arriving (removed)
const char* to_string(DisappearReason reason);

struct VehicleDisappeared {
  double time_s = 0.0;
  std::uint32_t station_id = 0;
  std::string sumo_id;
  DisappearReason reason = DisappearReason::arrived;
};

// One vehicle's beacon: what its own sensors say (the LED parameters are in its config).
struct Beacon {
  double time_s = 0.0;
  std::uint32_t station_id = 0;
  double heading_deg = 0.0;        // compass: degrees clockwise from north, [0, 360)
  double heading_sigma_deg = 0.0;  // white noise plus bias, combined
  double speed_mps = 0.0;
  double yaw_rate_rad_s = 0.0;     // counter-clockwise positive, from the true motion
  // Displacement of the vehicle centre since this station's previous beacon, in the body frame
  // of that beacon (x forward, y left) [m]. Unavailable (false, zeros) on the first beacon
  // and the first after a teleport.
  bool displacement_valid = false;
  double disp_forward_m = 0.0, disp_left_m = 0.0;
  double disp_sigma_m = 0.0;       // per component
  // The displacements summed since the odometer's epoch began (the first beacon, and again after
  // each teleport), each turned into world axes by the reported heading of the beacon it starts
  // from: what a receiver differences when beacons are lost (the wire's odom_*).
  Eigen::Vector2d odometer_m = Eigen::Vector2d::Zero();
  double odometer_variance_m2 = 0.0;
  std::uint32_t odometer_epoch = 0;
  double length_m = 0.0, width_m = 0.0;
};

// One vehicle's simulated GNSS fix of its centre (for the gnss_diff baseline; no DDS topic),
// made at each beacon time.
struct GnssFix {
  double time_s = 0.0;
  std::uint32_t station_id = 0;
  double east_m = 0.0, north_m = 0.0;  // ENU [m]: true centre + Gauss-Markov error
  double sigma_m = 0.0;                // stationary standard deviation per axis
};

struct PhotodiodeSample {
  double time_s = 0.0;
  std::uint32_t rx_station_id = 0, detector_id = 0, tx_station_id = 0, led_id = 0;
  double rss_w = 0.0;        // the noisy reading (may be <= 0 when noise dominates)
  double noiseless_w = 0.0;  // what the channel model gives, for diagnostics
};

struct GroundTruth {
  double time_s = 0.0;
  std::uint32_t station_id = 0;
  Pose2 pose;                 // vehicle centre, world frame (ENU)
  double heading_deg = 0.0;   // degrees clockwise from north, [0, 360)
  double speed_mps = 0.0;
};

// Receives the bridge's output. Every handler defaults to doing nothing. Within one step the
// order is: appeared, beacons and samples in time order (each beacon followed by that
// vehicle's GNSS fix), ground truth, disappeared, step end.
class BridgeSink {
 public:
  virtual ~BridgeSink() = default;
  virtual void on_vehicle_appeared(const VehicleAppeared&) {}
  virtual void on_vehicle_disappeared(const VehicleDisappeared&) {}
  virtual void on_beacon(const Beacon&) {}
  virtual void on_gnss_fix(const GnssFix&) {}
  virtual void on_photodiode_sample(const PhotodiodeSample&) {}
  virtual void on_ground_truth(const GroundTruth&) {}
  virtual void on_step_end(double /*time_s*/) {}
};

struct BridgeConfig {
  double beacon_period_s = 0.05;     // 20 Hz
  // Each vehicle's beacons at a phase of its own, drawn once per vehicle (uniform over one beacon
  // period, from a stream of its own), as unsynchronised clocks on real vehicles: a neighbour's
  // beacons then fall between the receiver's own and between its photodiode samples, which the
  // localization service bridges. false: every vehicle beacons on one tick, aligned with the
  // samples (the default until the demo's targets were shown to hold without it).
  bool unaligned_beacon_clocks = true;
  double sample_period_s = 0.01;     // 100 Hz photodiode samples (poses interpolated between steps)
  FleetKind fleet = FleetKind::single;
  OpticsConfig optics;
  // Compass (issue 6): white sigma per beacon and a constant bias per vehicle.
  double compass_white_sigma_deg = 0.5;
  double compass_bias_sigma_deg = 0.5;
  // Odometry (issue 6): speed sigma and accelerometer noise density (150 ug/sqrt(Hz)).
  double odometry_speed_sigma_mps = 0.02;
  double odometry_accel_density = 150e-6 * 9.80665;  // m/s^2/sqrt(Hz)
  // GNSS (issue 6, for the gnss_diff baseline): 1.5 m per axis, Gauss-Markov with 10 s
  // correlation time, per vehicle; drawn from a random stream of its own, so that the other
  // sensors' draws do not depend on it.
  GnssNoiseParams gnss;
  std::uint64_t seed = 1;            // every random draw derives from it
  // Station ids count up from here in order of departure (below kFirstInfrastructureStationId).
  std::uint32_t first_station_id = 1;
  // Fixed lights overhead (a tunnel's or garage's: io::read_light_map), seen by the vehicles'
  // roof photodiodes; their samples carry the light's id as tx_station_id and led_id 0.
  std::vector<FixedLight> fixed_lights;
  // Overrides default_vehicle_config (e.g. from a fleet file); called once per vehicle.
  std::function<VehicleConfig(const VehicleDescription&, std::uint32_t station_id)> vehicle_config;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct BridgeCounters {
  std::uint64_t steps = 0, appeared = 0, disappeared = 0, teleports = 0;
  std::uint64_t beacons = 0, gnss_fixes = 0, samples = 0, truths = 0;
  OpticsCounters optics;
};

class Bridge {
 public:
  // The traffic simulation must outlive the bridge. Throws std::invalid_argument on an
  // invalid configuration, including a step length that is not positive.
  Bridge(TrafficSimulation& traffic, const BridgeConfig& config);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  void add_sink(BridgeSink& sink);  // not owned; must outlive the bridge's use

  // One SUMO step and everything it implies for the sinks. Returns the new simulation time.
  // Throws TrafficError when SUMO fails: the sinks then have every earlier step, whole, and
  // nothing of this one.
  double step();
  // Steps until the simulation time reaches until_s or the scenario's end (or the traffic is
  // over when stop_when_empty): returns the number of steps made.
  std::uint64_t run_until(double until_s, bool stop_when_empty = true);

  double time_s() const;
  const BridgeConfig& config() const { return config_; }
  const BridgeCounters& counters() const;
  // SUMO id -> station id of every vehicle seen so far (ids are never reused).
  const std::map<std::string, std::uint32_t>& station_ids() const;
  std::optional<std::uint32_t> station_id(const std::string& sumo_id) const;

 private:
  struct Impl;
  BridgeConfig config_;  // before impl_, which refers to it
  std::unique_ptr<Impl> impl_;
};

}  // namespace v2vlp::sim_bridge
