// A TraCI client to a SUMO server through libtraci.
#include <libsumo/libtraci.h>

#include <atomic>
#include <stdexcept>

namespace api = libtraci;
#define V2VLP_SUMO_API_NAME "libtraci"
#include "sumo_api_impl.inc"

namespace v2vlp::sim_bridge {
namespace {

// libtraci's free functions act on one current connection; the bridge keeps one at a time.
std::atomic<bool> g_libtraci_in_use{false};

class LibtraciSimulation final : public ApiSimulation {
 public:
  explicit LibtraciSimulation(const LibtraciOptions& o) {
    if (g_libtraci_in_use.exchange(true))
      throw std::runtime_error("libtraci: another TraCI connection of the bridge is open in this process");
    const std::string where = o.host + ":" + std::to_string(o.port);
    server_ = "the SUMO server at " + where;
    try {
      try {
        api::Simulation::init(o.port, o.connect_retries, o.host);
      } catch (const std::exception& e) {
        throw std::runtime_error("libtraci: cannot connect to SUMO at " + where + ": " + e.what());
      }
      connected_ = true;
      try {
        api::Simulation::setOrder(o.order);
      } catch (const std::exception& e) {
        throw std::runtime_error("libtraci: SUMO at " + where + " refused client order " + std::to_string(o.order) +
                                 ": " + e.what());
      }
      start();
    } catch (...) {
      if (connected_) close_quietly();
      g_libtraci_in_use = false;
      throw;
    }
  }
  ~LibtraciSimulation() override {
    close_quietly();
    g_libtraci_in_use = false;
  }

 private:
  void close_quietly() noexcept {
    try {
      api::Simulation::close();
    } catch (...) {
    }
    connected_ = false;
  }
  bool connected_ = false;
};

}  // namespace

LibtraciOptions parse_traci_address(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == host_port.size())
    throw std::invalid_argument("traci: expected HOST:PORT, got '" + host_port + "'");
  LibtraciOptions o;
  o.host = host_port.substr(0, colon);
  const std::string port = host_port.substr(colon + 1);
  std::size_t used = 0;
  long p = -1;
  try {
    p = std::stol(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != port.size() || p < 1 || p > 65535)
    throw std::invalid_argument("traci: port must be an integer in [1, 65535], got '" + port + "'");
  o.port = static_cast<int>(p);
  return o;
}

std::unique_ptr<TrafficSimulation> make_libtraci_simulation(const LibtraciOptions& options) {
  if (options.host.empty()) throw std::invalid_argument("traci: host is empty");
  if (options.port < 1 || options.port > 65535)
    throw std::invalid_argument("traci: port must be in [1, 65535], got " + std::to_string(options.port));
  if (options.order < 1) throw std::invalid_argument("traci_order must be >= 1, got " + std::to_string(options.order));
  if (options.connect_retries < 0)
    throw std::invalid_argument("traci connect_retries must be >= 0, got " + std::to_string(options.connect_retries));
  return std::make_unique<LibtraciSimulation>(options);
}

}  // namespace v2vlp::sim_bridge
