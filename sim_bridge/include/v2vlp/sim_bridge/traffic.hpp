#pragma once
// Access to SUMO behind one interface, with two implementations that share their code:
//  - libsumo: SUMO embedded in this process (default; one simulation per process at a time);
//  - libtraci: a TraCI client to a SUMO server started elsewhere (co-simulation).
// Both libraries live in one executable: they export the same data types and socket code
// (libsumo::TraCI*, tcpip::*), built from the same SUMO sources, so the dynamic linker binds
// those to one copy; their APIs are in separate namespaces (libsumo::, libtraci::).

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "v2vlp/sim_bridge/fleets.hpp"

namespace v2vlp::sim_bridge {

// One vehicle's state after a step, in SUMO's terms (converted by sumo_to_centre_pose).
struct VehicleKinematics {
  std::string sumo_id;
  double front_x_m = 0.0, front_y_m = 0.0;  // front-bumper centre, network coordinates
  double angle_deg = 0.0;                   // degrees clockwise from north
  double speed_mps = 0.0;
};

struct TrafficStep {
  double time_s = 0.0;                     // simulation time after the step
  std::vector<VehicleKinematics> vehicles;  // every vehicle on the network, sorted by id
  std::vector<std::string> departed;        // entered the network in this step
  std::vector<std::string> arrived;         // left the network for good in this step
  std::vector<std::string> teleport_started, teleport_ended;
};

struct SumoVersion {
  int api = 0;             // TraCI API level
  std::string text;        // e.g. "SUMO 1.15.0"
  int major = 0, minor = 0, patch = 0;
};
// Parses SUMO's version string ("SUMO 1.15.0", "SUMO v1_15_0+0123"); major = 0 when it cannot.
SumoVersion parse_sumo_version(int api, const std::string& text);
// Oldest SUMO the bridge is tested with.
inline constexpr int kMinSumoMajor = 1, kMinSumoMinor = 15;

// SUMO failed during the run (an error it reported, or a TraCI server that went away): the
// message names the library, the server (libtraci) and the simulation time of the last step that
// completed. The simulation cannot go on; what was emitted up to time_s() is complete.
class TrafficError : public std::runtime_error {
 public:
  TrafficError(const std::string& what, double time_s) : std::runtime_error(what), time_s_(time_s) {}
  double time_s() const { return time_s_; }  // the last completed step's time

 private:
  double time_s_;
};

class TrafficSimulation {
 public:
  virtual ~TrafficSimulation() = default;
  virtual const SumoVersion& version() const = 0;
  virtual double step_length_s() const = 0;
  virtual double time_s() const = 0;
  // Advances one step. Throws TrafficError when SUMO fails (then and in the two below).
  virtual TrafficStep step() = 0;
  virtual VehicleDescription describe(const std::string& sumo_id) = 0;
  // Vehicles on the network plus those still to depart: 0 when the traffic is over.
  virtual int min_expected_vehicles() = 0;
  // The scenario's end (the .sumocfg's <end>), or +infinity when it has none. libsumo keeps
  // stepping past it; a TraCI server closes the connection there.
  virtual double end_time_s() const = 0;
};

struct LibsumoOptions {
  std::string sumocfg;                   // scenario, a .sumocfg file
  double step_length_s = 0.05;
  long seed = 1;                         // SUMO's random seed (driver imperfection etc.)
  std::vector<std::string> extra_args;   // appended to SUMO's command line
};
// Loads the scenario into the embedded SUMO. Throws std::invalid_argument on invalid options
// (naming the field), std::runtime_error when SUMO refuses the scenario, when its version is
// older than kMinSumo*, or when another embedded simulation is alive in this process.
std::unique_ptr<TrafficSimulation> make_libsumo_simulation(const LibsumoOptions& options);

struct LibtraciOptions {
  // The loopback address rather than "localhost": a minimal system (a build chroot, a bare
  // container) may have no /etc/hosts to resolve the name, and libtraci then retries an "invalid
  // network address" until it gives up.
  std::string host = "127.0.0.1";
  int port = 8813;
  int order = 1;           // --traci-order: this client's place among the server's clients
  int connect_retries = 60;  // one per second, while the server starts
};
// "HOST:PORT" -> host and port; throws std::invalid_argument naming `traci` when malformed.
LibtraciOptions parse_traci_address(const std::string& host_port);
// Connects to a running SUMO server. The server owns the step length (its --step-length).
// Throws std::runtime_error when the connection fails or the server is too old.
std::unique_ptr<TrafficSimulation> make_libtraci_simulation(const LibtraciOptions& options);

}  // namespace v2vlp::sim_bridge
