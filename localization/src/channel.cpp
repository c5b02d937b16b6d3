#include "v2vlp/localization/channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {

namespace {
void require(bool ok, const char* field, const std::string& rule, double value) {
  if (!ok) throw std::invalid_argument(std::string(field) + " must be " + rule + " (got " + std::to_string(value) + ")");
}
bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

double Emitter::lambertian_order_from_half_angle(double half_angle) {
  require(std::isfinite(half_angle) && half_angle > 0.0 && half_angle < kPi / 2.0, "half_power_semi_angle",
          "in (0, pi/2) rad", half_angle);
  return -std::log(2.0) / std::log(std::cos(half_angle));
}

void Emitter::validate() const {
  require(positive_finite(power_w), "emitter.power_w", "finite and > 0", power_w);
  require(positive_finite(lambertian_order), "emitter.lambertian_order", "finite and > 0", lambertian_order);
}

double Detector::concentrator_gain(double refractive_index, double fov_rad, double filter_gain) {
  require(positive_finite(refractive_index), "refractive_index", "finite and > 0", refractive_index);
  require(std::isfinite(fov_rad) && fov_rad > 0.0 && fov_rad <= kPi / 2.0, "fov_rad", "in (0, pi/2]", fov_rad);
  require(positive_finite(filter_gain), "filter_gain", "finite and > 0", filter_gain);
  const double s = std::sin(fov_rad);
  return filter_gain * refractive_index * refractive_index / (s * s);
}

void Detector::validate() const {
  require(positive_finite(area_m2), "detector.area_m2", "finite and > 0", area_m2);
  require(positive_finite(gain), "detector.gain", "finite and > 0", gain);
  require(std::isfinite(fov_rad) && fov_rad > 0.0 && fov_rad <= kPi / 2.0, "detector.fov_rad", "in (0, pi/2]", fov_rad);
  require(std::isfinite(noise_w), "detector.noise_w", "finite", noise_w);
}

LinkAngles link_angles(double bearing, double led_yaw, double pd_yaw) {
  LinkAngles a;
  a.bearing = wrap_pi(bearing);
  a.irradiance = wrap_pi(bearing + kPi - led_yaw);
  a.incidence = wrap_pi(bearing - pd_yaw);
  return a;
}

Channel::Channel(const Emitter& emitter, const Detector& detector) {
  emitter.validate();
  detector.validate();
  m_ = emitter.lambertian_order;
  k_ = emitter.power_w * detector.area_m2 * detector.gain * (m_ + 1.0) / (2.0 * kPi);
  // Each factor can be valid while the product over- or underflows (1e200 W x 1e200 m^2).
  require(positive_finite(k_), "channel constant K = P_t A g (m+1) / 2pi (emitter.power_w, detector.area_m2, detector.gain)",
          "finite and > 0", k_);
  n_ = detector.noise_w;
  fov_ = detector.fov_rad;
}

Channel Channel::from_constants(double k, double lambertian_order, double noise_w, double fov_rad) {
  require(positive_finite(k), "channel.k", "finite and > 0", k);
  require(positive_finite(lambertian_order), "channel.lambertian_order", "finite and > 0", lambertian_order);
  require(std::isfinite(noise_w), "channel.noise_w", "finite", noise_w);
  require(std::isfinite(fov_rad) && fov_rad > 0.0 && fov_rad <= kPi / 2.0, "channel.fov_rad", "in (0, pi/2]", fov_rad);
  return Channel(k, lambertian_order, noise_w, fov_rad);
}

bool Channel::admissible(double irradiance, double incidence) const {
  return std::abs(irradiance) < kPi / 2.0 && std::abs(incidence) < fov_;
}

double Channel::angular_gain(double irradiance, double incidence) const {
  if (!admissible(irradiance, incidence)) return 0.0;
  return std::pow(std::cos(irradiance), m_) * std::cos(incidence);
}

std::optional<double> Channel::received_power(double distance_m, const LinkAngles& angles) const {
  if (!(distance_m > 0.0) || !std::isfinite(distance_m) || !admissible(angles.irradiance, angles.incidence))
    return std::nullopt;
  return k_ * angular_gain(angles.irradiance, angles.incidence) / (distance_m * distance_m) + n_;
}

std::optional<double> Channel::received_power(const Eigen::Vector2d& led_position, double led_yaw,
                                              const Eigen::Vector2d& pd_position, double pd_yaw) const {
  const Eigen::Vector2d v = led_position - pd_position;
  const double d = v.norm();
  if (!(d > 0.0)) return std::nullopt;
  return received_power(d, link_angles(std::atan2(v.y(), v.x()), led_yaw, pd_yaw));
}

}  // namespace v2vlp
