// The TrafficSimulation over SUMO's C++ client API, written once for both libraries.
// Included by libsumo_simulation.cpp (api = libsumo) and libtraci_simulation.cpp
// (api = libtraci): the two APIs are identical apart from their namespace and start-up.
// Expects V2VLP_SUMO_API_NAME ("libsumo" / "libtraci") and the namespace alias `api`.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "v2vlp/sim_bridge/traffic.hpp"

namespace v2vlp::sim_bridge {
namespace {

// SUMO reports "no value" (e.g. the position of a teleporting vehicle) as this sentinel.
bool sumo_value_valid(double v) { return std::isfinite(v) && v != libsumo::INVALID_DOUBLE_VALUE; }

class ApiSimulation : public TrafficSimulation {
 public:
  ApiSimulation() = default;
  ~ApiSimulation() override = default;

  // Reads the version and step length; throws std::runtime_error when SUMO is too old.
  void start() {
    const auto v = api::Simulation::getVersion();
    version_ = parse_sumo_version(v.first, v.second);
    if (version_.major < kMinSumoMajor || (version_.major == kMinSumoMajor && version_.minor < kMinSumoMinor))
      throw std::runtime_error(std::string(V2VLP_SUMO_API_NAME) + ": SUMO '" + v.second + "' is older than " +
                               std::to_string(kMinSumoMajor) + "." + std::to_string(kMinSumoMinor) +
                               ", the oldest the bridge supports");
    step_length_ = api::Simulation::getDeltaT();
    // SUMO answers -1 when the configuration sets no end.
    const double end = api::Simulation::getEndTime();
    end_time_ = end >= 0.0 ? end : std::numeric_limits<double>::infinity();
    time_ = api::Simulation::getTime();
    // Vehicles already on the network (a server stepped before we joined).
    for (const std::string& id : api::Vehicle::getIDList()) subscribe(id);
  }

  // Runs one call into SUMO: any failure becomes a TrafficError naming the library, the server
  // (libtraci), the call and the simulation time of the last completed step. libtraci reports a
  // server that went away as a socket error (a std::runtime_error), an error answer of the
  // server as a libsumo::TraCIException.
  template <class F>
  auto call(const std::string& what, F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const libsumo::TraCIException& e) {
      throw TrafficError(prefix() + (server_.empty() ? "SUMO" : server_) + " refused " + what + " at simulation time " +
                             time_text() + " s: " + e.what(), time_);
    } catch (const std::exception& e) {
      throw TrafficError(prefix() + (server_.empty() ? "SUMO failed" : "lost the connection to " + server_) +
                             " at simulation time " + time_text() + " s (" + what + "): " + e.what(), time_);
    }
  }

  const SumoVersion& version() const override { return version_; }
  double step_length_s() const override { return step_length_; }
  double time_s() const override { return time_; }
  double end_time_s() const override { return end_time_; }

  TrafficStep step() override {
    TrafficStep s;
    call("step", [&] {
      api::Simulation::step();
      s.time_s = api::Simulation::getTime();
      s.departed = api::Simulation::getDepartedIDList();
      s.arrived = api::Simulation::getArrivedIDList();
      s.teleport_started = api::Simulation::getStartingTeleportIDList();
      s.teleport_ended = api::Simulation::getEndingTeleportIDList();
      for (const std::string& id : s.departed) subscribe(id);
      for (const std::string& id : s.arrived) subscribed_.erase(id);
      const auto results = api::Vehicle::getAllSubscriptionResults();
      const std::set<std::string> teleporting(s.teleport_started.begin(), s.teleport_started.end());
      for (const auto& [id, values] : results) {
        if (teleporting.count(id) != 0) continue;  // off the network until it ends
        VehicleKinematics k;
        k.sumo_id = id;
        const auto pos = std::dynamic_pointer_cast<libsumo::TraCIPosition>(values.at(libsumo::VAR_POSITION));
        const auto angle = std::dynamic_pointer_cast<libsumo::TraCIDouble>(values.at(libsumo::VAR_ANGLE));
        const auto speed = std::dynamic_pointer_cast<libsumo::TraCIDouble>(values.at(libsumo::VAR_SPEED));
        if (!pos || !angle || !speed) continue;
        k.front_x_m = pos->x;
        k.front_y_m = pos->y;
        k.angle_deg = angle->value;
        k.speed_mps = speed->value;
        if (!sumo_value_valid(k.front_x_m) || !sumo_value_valid(k.front_y_m) || !sumo_value_valid(k.angle_deg) ||
            !sumo_value_valid(k.speed_mps))
          continue;  // not on the network (teleporting, parked off-road)
        s.vehicles.push_back(std::move(k));
      }
    });
    time_ = s.time_s;  // only now: a failure names the last step that completed
    std::sort(s.vehicles.begin(), s.vehicles.end(),
              [](const VehicleKinematics& a, const VehicleKinematics& b) { return a.sumo_id < b.sumo_id; });
    return s;
  }

  VehicleDescription describe(const std::string& sumo_id) override {
    return call("describe vehicle '" + sumo_id + "'", [&] {
      VehicleDescription d;
      d.sumo_id = sumo_id;
      d.type_id = api::Vehicle::getTypeID(sumo_id);
      d.vehicle_class = api::Vehicle::getVehicleClass(sumo_id);
      d.length_m = api::Vehicle::getLength(sumo_id);
      d.width_m = api::Vehicle::getWidth(sumo_id);
      return d;
    });
  }

  int min_expected_vehicles() override {
    return call("getMinExpectedNumber", [] { return api::Simulation::getMinExpectedNumber(); });
  }

 protected:
  // "the SUMO server at HOST:PORT" for a TraCI client; empty for the embedded SUMO.
  std::string server_;

 private:
  static std::string prefix() { return std::string(V2VLP_SUMO_API_NAME) + ": "; }
  std::string time_text() const {
    std::ostringstream o;
    o << time_;
    return o.str();
  }
  void subscribe(const std::string& id) {
    if (!subscribed_.insert(id).second) return;
    api::Vehicle::subscribe(id, {libsumo::VAR_POSITION, libsumo::VAR_ANGLE, libsumo::VAR_SPEED});
  }

  SumoVersion version_;
  double step_length_ = 0.0, time_ = 0.0, end_time_ = 0.0;
  std::set<std::string> subscribed_;
};

}  // namespace
}  // namespace v2vlp::sim_bridge
