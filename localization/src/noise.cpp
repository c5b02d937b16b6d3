#include "v2vlp/localization/noise.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {

namespace {
constexpr double kElectronCharge = 1.602176634e-19;  // q [C]
constexpr double kBoltzmann = 1.380649e-23;          // k [J/K]

void require_positive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string(field) + " must be finite and > 0 (got " + std::to_string(v) + ")");
}
void require_non_negative(double v, const char* field) {
  if (!(std::isfinite(v) && v >= 0.0)) throw std::invalid_argument(std::string(field) + " must be finite and >= 0 (got " + std::to_string(v) + ")");
}
}  // namespace

ShotThermalParams ShotThermalParams::night() {
  ShotThermalParams p;
  p.background_current_a = 51e-6;
  return p;
}

ShotThermalParams ShotThermalParams::day() {
  ShotThermalParams p;
  p.background_current_a = 740e-6;
  return p;
}

void ShotThermalParams::validate() const {
  require_positive(responsivity_a_per_w, "noise.responsivity_a_per_w");
  require_positive(bandwidth_hz, "noise.bandwidth_hz");
  require_non_negative(background_current_a, "noise.background_current_a");
  require_positive(temperature_k, "noise.temperature_k");
  require_positive(open_loop_gain, "noise.open_loop_gain");
  require_positive(fet_transconductance_s, "noise.fet_transconductance_s");
  require_non_negative(fet_channel_noise_factor, "noise.fet_channel_noise_factor");
  require_non_negative(capacitance_f_per_m2, "noise.capacitance_f_per_m2");
  require_non_negative(i2, "noise.i2");
  require_non_negative(i3, "noise.i3");
  if (averaged_symbols < 1) throw std::invalid_argument("noise.averaged_symbols must be >= 1");
}

ShotThermalNoise::ShotThermalNoise(const ShotThermalParams& p, double area_m2) : params_(p) {
  p.validate();
  require_positive(area_m2, "detector.area_m2");
  const double b = p.bandwidth_hz;
  const double kt = kBoltzmann * p.temperature_k;
  // Current variances [A^2] (Komine & Nakagawa): shot noise of the signal 2 q gamma P B, of the
  // background 2 q I_bg I2 B; thermal noise of the feedback resistor and of the FET channel.
  const double background = 2.0 * kElectronCharge * p.background_current_a * p.i2 * b;
  const double thermal = 8.0 * kPi * kt / p.open_loop_gain * p.capacitance_f_per_m2 * area_m2 * p.i2 * b * b +
                         16.0 * kPi * kPi * kt * p.fet_channel_noise_factor / p.fet_transconductance_s *
                             std::pow(p.capacitance_f_per_m2 * area_m2, 2) * p.i3 * b * b * b;
  // Referred to the optical input (divide by gamma^2) and averaged over n readings.
  const double to_optical = 1.0 / (p.responsivity_a_per_w * p.responsivity_a_per_w * p.averaged_symbols);
  signal_coeff_ = 2.0 * kElectronCharge * p.responsivity_a_per_w * b * to_optical;
  floor_variance_ = (background + thermal) * to_optical;
}

double ShotThermalNoise::sigma_w(double received_power_w) const {
  return std::sqrt(floor_variance_ + signal_coeff_ * std::max(0.0, received_power_w));
}

double ShotThermalNoise::sample(double received_power_w, Rng& rng) const {
  std::normal_distribution<double> n(0.0, sigma_w(received_power_w));
  return received_power_w + n(rng);
}

AwgnNoise::AwgnNoise(double sigma_w) : sigma_(sigma_w) { require_non_negative(sigma_w, "awgn.sigma_w"); }

double AwgnNoise::sample(double received_power_w, Rng& rng) const {
  if (sigma_ == 0.0) return received_power_w;
  std::normal_distribution<double> n(0.0, sigma_);
  return received_power_w + n(rng);
}

CompassNoise::CompassNoise(double bias_sigma_rad, double white_sigma_rad, Rng& rng) : bias_(0.0), white_(white_sigma_rad) {
  require_non_negative(bias_sigma_rad, "compass.bias_sigma_rad");
  require_non_negative(white_sigma_rad, "compass.white_sigma_rad");
  if (bias_sigma_rad > 0.0) bias_ = std::normal_distribution<double>(0.0, bias_sigma_rad)(rng);
}

double CompassNoise::measure(double true_yaw, Rng& rng) const {
  const double white = white_ > 0.0 ? std::normal_distribution<double>(0.0, white_)(rng) : 0.0;
  return wrap_pi(true_yaw + bias_ + white);
}

OdometryNoise::OdometryNoise(double speed_sigma_mps, double accel_density) : speed_sigma_(speed_sigma_mps), accel_density_(accel_density) {
  require_non_negative(speed_sigma_mps, "odometry.speed_sigma_mps");
  require_non_negative(accel_density, "odometry.accel_density_mps2_per_sqrthz");
}

double OdometryNoise::odometry_sigma_m(double dt_s) const {
  if (!(dt_s > 0.0)) return 0.0;
  const double from_speed = speed_sigma_ * dt_s;
  const double from_accel = accel_density_ * std::sqrt(dt_s * dt_s * dt_s / 3.0);
  return std::hypot(from_speed, from_accel);
}

Eigen::Vector2d OdometryNoise::measure(const Eigen::Vector2d& true_displacement, double dt_s, Rng& rng) const {
  const double sigma = odometry_sigma_m(dt_s);
  if (sigma == 0.0) return true_displacement;
  std::normal_distribution<double> n(0.0, sigma);
  const double ex = n(rng);
  const double ey = n(rng);
  return true_displacement + Eigen::Vector2d(ex, ey);
}

}  // namespace v2vlp
