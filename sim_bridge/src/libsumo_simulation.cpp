// SUMO embedded in this process through libsumo.
#include <libsumo/libsumo.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>

namespace api = libsumo;
#define V2VLP_SUMO_API_NAME "libsumo"
#include "sumo_api_impl.inc"

namespace v2vlp::sim_bridge {
namespace {

// libsumo holds one simulation per process (its state is global).
std::atomic<bool> g_libsumo_in_use{false};

class LibsumoSimulation final : public ApiSimulation {
 public:
  explicit LibsumoSimulation(const LibsumoOptions& o) {
    if (g_libsumo_in_use.exchange(true))
      throw std::runtime_error("libsumo: another embedded SUMO simulation is alive in this process");
    try {
#ifdef V2VLP_SUMO_HOME_DEFAULT
      // SUMO validates its XML against the schemas under SUMO_HOME; without it, it warns and
      // may try to fetch them from the web.
      setenv("SUMO_HOME", V2VLP_SUMO_HOME_DEFAULT, /*overwrite=*/0);
#endif
      std::vector<std::string> args = {"-c", o.sumocfg, "--step-length", std::to_string(o.step_length_s),
                                       "--seed", std::to_string(o.seed), "--no-step-log", "true"};
      args.insert(args.end(), o.extra_args.begin(), o.extra_args.end());
      try {
        api::Simulation::load(args);
      } catch (const std::exception& e) {
        throw std::runtime_error("libsumo: cannot load '" + o.sumocfg + "': " + e.what());
      }
      loaded_ = true;
      start();
    } catch (...) {
      if (loaded_) close_quietly();
      g_libsumo_in_use = false;
      throw;
    }
  }
  ~LibsumoSimulation() override {
    close_quietly();
    g_libsumo_in_use = false;
  }

 private:
  void close_quietly() noexcept {
    try {
      api::Simulation::close();
    } catch (...) {
    }
    loaded_ = false;
  }
  bool loaded_ = false;
};

}  // namespace

std::unique_ptr<TrafficSimulation> make_libsumo_simulation(const LibsumoOptions& options) {
  if (options.sumocfg.empty()) throw std::invalid_argument("sumocfg: no scenario file given");
  if (!(options.step_length_s > 0.0) || !std::isfinite(options.step_length_s))
    throw std::invalid_argument("step_length_s must be finite and > 0, got " + std::to_string(options.step_length_s));
  return std::make_unique<LibsumoSimulation>(options);
}

}  // namespace v2vlp::sim_bridge
