#pragma once
// Radio loss between the simulated vehicles and their receivers (issue 5's fault tests): passes
// every event on to another sink, except that each beacon (with its GNSS fix) and each
// photodiode sample is lost with a fixed probability, independently, from a random stream of
// its own (so that the sensors' draws do not change with the loss). Put it in front of the DDS
// sink only: the CSV files and links.csv keep what the sensors measured and what was visible.

#include <cstdint>
#include <random>

#include "v2vlp/sim_bridge/bridge.hpp"

namespace v2vlp::sim_bridge {

class LossySink final : public BridgeSink {
 public:
  // Throws std::invalid_argument unless 0 <= probability < 1.
  LossySink(BridgeSink& next, double probability, std::uint64_t seed);
  void on_vehicle_appeared(const VehicleAppeared& e) override { next_.on_vehicle_appeared(e); }
  void on_vehicle_disappeared(const VehicleDisappeared& e) override { next_.on_vehicle_disappeared(e); }
  void on_beacon(const Beacon& b) override;
  void on_gnss_fix(const GnssFix& f) override { next_.on_gnss_fix(f); }
  void on_photodiode_sample(const PhotodiodeSample& s) override;
  void on_ground_truth(const GroundTruth& g) override { next_.on_ground_truth(g); }
  void on_step_end(double t) override { next_.on_step_end(t); }
  std::uint64_t dropped_beacons() const { return dropped_beacons_; }
  std::uint64_t dropped_samples() const { return dropped_samples_; }

 private:
  bool lose() { return probability_ > 0.0 && uniform_(rng_) < probability_; }
  BridgeSink& next_;
  double probability_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint64_t dropped_beacons_ = 0, dropped_samples_ = 0;
};

}  // namespace v2vlp::sim_bridge
