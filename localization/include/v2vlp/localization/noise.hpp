#pragma once
// Noise models, each drawing from a caller-owned seeded generator so that every run repeats.

#include <Eigen/Core>
#include <random>

namespace v2vlp {

using Rng = std::mt19937_64;

// Shot + thermal receiver noise (Komine & Nakagawa 2004; the parameters of seed 002 Table 2),
// expressed as the standard deviation of the optical-power reading [W].
struct ShotThermalParams {
  double responsivity_a_per_w = 0.54;    // gamma (seed 002; the v2vlp fleets use 0.5)
  double bandwidth_hz = 10e6;            // B (seed 002 uses 640 kHz; vehicular VLC 10 MHz)
  double background_current_a = 51e-6;   // I_bg: night ~51 uA, indirect daylight ~740 uA
  double temperature_k = 295.0;          // T_k
  double open_loop_gain = 10.0;          // G_o
  double fet_transconductance_s = 30e-3; // g_m
  double fet_channel_noise_factor = 1.5; // Gamma
  double capacitance_f_per_m2 = 112e-12 / 1e-4;  // eta = 112 pF/cm^2
  double i2 = 0.562;                     // noise bandwidth factors
  double i3 = 0.0868;
  int averaged_symbols = 1;              // readings averaged per RSS value (noise / sqrt(n))

  static ShotThermalParams night();      // I_bg = 51 uA
  static ShotThermalParams day();        // I_bg = 740 uA
  void validate() const;                 // throws std::invalid_argument naming the field
};

class ShotThermalNoise {
 public:
  // Throws std::invalid_argument on invalid parameters or area.
  ShotThermalNoise(const ShotThermalParams& params, double detector_area_m2);
  // Standard deviation of the optical-power reading [W] at a received optical power [W].
  double sigma_w(double received_power_w) const;
  double sample(double received_power_w, Rng& rng) const;
  const ShotThermalParams& params() const { return params_; }

 private:
  ShotThermalParams params_;
  double signal_coeff_;    // variance per watt of signal (shot noise of the signal) [W^2 / W]
  double floor_variance_;  // background shot + thermal [W^2]
};

// Plain additive white Gaussian noise on the reading (seed 001).
class AwgnNoise {
 public:
  explicit AwgnNoise(double sigma_w);  // throws unless sigma_w >= 0 and finite
  double sigma_w(double /*received_power_w*/) const { return sigma_; }
  double sample(double received_power_w, Rng& rng) const;

 private:
  double sigma_;
};

// Compass: a constant bias per vehicle (drawn once) plus white noise per reading.
class CompassNoise {
 public:
  // Draws the bias from N(0, bias_sigma). Throws std::invalid_argument on negative or non-finite sigmas.
  CompassNoise(double bias_sigma_rad, double white_sigma_rad, Rng& rng);
  double bias_rad() const { return bias_; }
  double white_sigma_rad() const { return white_; }
  // A measured yaw, wrapped to (-pi, pi].
  double measure(double true_yaw, Rng& rng) const;

 private:
  double bias_, white_;
};

// Odometry: the displacement between two beacons from the speed sensor and the accelerometer.
// Over an interval dt a speed error sigma_v contributes sigma_v dt; white accelerometer noise of
// density q [m/s^2/sqrt(Hz)] integrated twice contributes q sqrt(dt^3 / 3) (a velocity random
// walk integrated once more). Both components of the displacement get the root sum of squares.
class OdometryNoise {
 public:
  // Throws std::invalid_argument unless both are finite and >= 0. 150 ug/sqrt(Hz) is
  // 150e-6 * 9.80665 m/s^2/sqrt(Hz).
  OdometryNoise(double speed_sigma_mps, double accel_density_mps2_per_sqrthz);
  // Standard deviation of each displacement component over an interval dt [s].
  double odometry_sigma_m(double dt_s) const;
  // A measured displacement (forward, left) for the true one.
  Eigen::Vector2d measure(const Eigen::Vector2d& true_displacement, double dt_s, Rng& rng) const;

 private:
  double speed_sigma_, accel_density_;
};

}  // namespace v2vlp
