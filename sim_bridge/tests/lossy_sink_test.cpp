#include "v2vlp/sim_bridge/lossy_sink.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace v2vlp::sim_bridge {
namespace {

struct Counter : BridgeSink {
  int beacons = 0, samples = 0, truths = 0, appeared = 0;
  void on_beacon(const Beacon&) override { ++beacons; }
  void on_photodiode_sample(const PhotodiodeSample&) override { ++samples; }
  void on_ground_truth(const GroundTruth&) override { ++truths; }
  void on_vehicle_appeared(const VehicleAppeared&) override { ++appeared; }
};

TEST(LossySink, LosesTheGivenShareOfBeaconsAndSamplesAndNothingElse) {
  Counter c;
  LossySink lossy(c, 0.3, 7);
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    lossy.on_beacon({});
    lossy.on_photodiode_sample({});
    lossy.on_ground_truth({});
  }
  lossy.on_vehicle_appeared({});
  // Binomial(20000, 0.7): standard deviation sqrt(20000 * 0.21) = 65; 5 of them is 324.
  constexpr double kFiveSigmas = 5.0 * 64.8;
  EXPECT_NEAR(c.beacons, 0.7 * kN, kFiveSigmas);
  EXPECT_NEAR(c.samples, 0.7 * kN, kFiveSigmas);
  EXPECT_EQ(c.beacons + static_cast<int>(lossy.dropped_beacons()), kN);
  EXPECT_EQ(c.samples + static_cast<int>(lossy.dropped_samples()), kN);
  EXPECT_EQ(c.truths, kN) << "the truth is not a radio message";
  EXPECT_EQ(c.appeared, 1);
}

TEST(LossySink, ZeroLosesNothingAndAProbabilityOutsideZeroToOneIsRefused) {
  Counter c;
  LossySink none(c, 0.0, 1);
  for (int i = 0; i < 100; ++i) none.on_photodiode_sample({});
  EXPECT_EQ(c.samples, 100);
  for (double p : {-0.1, 1.0, 1.5, std::nan("")}) EXPECT_THROW(LossySink(c, p, 1), std::invalid_argument) << p;
}

}  // namespace
}  // namespace v2vlp::sim_bridge
