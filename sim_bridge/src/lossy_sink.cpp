#include "v2vlp/sim_bridge/lossy_sink.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace v2vlp::sim_bridge {

namespace {
// Salted so that the loss stream differs from every sensor stream of the same seed.
constexpr std::uint64_t kLossSalt = 0x6c6f7373ull;  // "loss"
}  // namespace

LossySink::LossySink(BridgeSink& next, double probability, std::uint64_t seed)
    : next_(next), probability_(probability), rng_(seed ^ kLossSalt) {
  if (!(probability >= 0.0 && probability < 1.0))
    throw std::invalid_argument("drop probability must be in [0, 1), got " + std::to_string(probability));
}

void LossySink::on_beacon(const Beacon& b) {
  if (lose()) {
    ++dropped_beacons_;
    return;
  }
  next_.on_beacon(b);
}

void LossySink::on_photodiode_sample(const PhotodiodeSample& s) {
  if (lose()) {
    ++dropped_samples_;
    return;
  }
  next_.on_photodiode_sample(s);
}

}  // namespace v2vlp::sim_bridge
