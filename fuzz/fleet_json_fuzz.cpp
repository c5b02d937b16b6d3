// FLEET.json: any bytes through read_fleet. Rejections are FleetErrors; an accepted fleet holds
// only vehicles the rest of the pipeline accepts (every emitter/detector pair makes a Channel,
// distinct ids, finite mounts).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_input.hpp"
#include "v2vlp/io/fleet.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace v2vlp;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  io::Fleet fleet;
  try {
    fleet = io::read_fleet(in, "FLEET.json");
  } catch (const io::FleetError& e) {
    V2VLP_FUZZ_CHECK(e.source() == "FLEET.json" && !e.reason().empty());
    return 0;
  }
  std::set<std::uint32_t> stations;
  for (const auto& v : fleet.vehicles) {
    V2VLP_FUZZ_CHECK(stations.insert(v.station_id).second);
    V2VLP_FUZZ_CHECK(fleet.find(v.station_id) == &v);
    V2VLP_FUZZ_CHECK(std::isfinite(v.length_m) && v.length_m > 0.0 && std::isfinite(v.width_m) && v.width_m > 0.0);
    for (const auto& e : v.emitters) {
      V2VLP_FUZZ_CHECK(v.find_emitter(e.led_id) == &e);
      V2VLP_FUZZ_CHECK(e.mount.allFinite() && std::isfinite(e.boresight_rad) && std::abs(e.boresight_rad) <= kPi);
      e.emitter.validate();  // throws (uncaught: a crash) when the reader let an invalid one through
    }
    for (const auto& d : v.detectors) {
      V2VLP_FUZZ_CHECK(v.find_detector(d.detector_id) == &d);
      V2VLP_FUZZ_CHECK(d.mount.allFinite() && std::isfinite(d.boresight_rad) && std::abs(d.boresight_rad) <= kPi);
      d.detector.validate();
    }
  }
  // A product of valid factors can still over- or underflow: the channel refuses it with
  // invalid_argument (configuration), never with anything else. Any vehicle's light may reach
  // any other's photodiode.
  for (const auto& tx : fleet.vehicles)
    for (const auto& e : tx.emitters)
      for (const auto& rx : fleet.vehicles)
        for (const auto& d : rx.detectors) {
          try {
            const Channel ch(e.emitter, d.detector);
            V2VLP_FUZZ_CHECK(std::isfinite(ch.k()) && ch.k() > 0.0);
          } catch (const std::invalid_argument&) {
          }
        }
  return 0;
}
