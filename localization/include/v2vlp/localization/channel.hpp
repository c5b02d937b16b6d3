#pragma once
// The one measurement model every v2vlp estimator shares (DESIGN.md, "Measurement model"):
//
//   P = K cos^m(phi) cos(theta) / d^2 + N     while |phi| < pi/2 and |theta| < FoV,
//   K = P_t A g (m + 1) / (2 pi),
//
// phi the irradiance angle at the LED, theta the incidence angle at the photodiode,
// d their distance, N the detector's residual offset.

#include <Eigen/Core>
#include <optional>

namespace v2vlp {

// A light emitter (LED). Invalid values throw std::invalid_argument naming the field.
struct Emitter {
  double power_w = 1.0;           // optical power P_t [W], > 0
  double lambertian_order = 1.0;  // m, > 0 (any real)

  // m = -ln 2 / ln(cos(half_angle)). Throws unless 0 < half_angle < pi/2.
  static double lambertian_order_from_half_angle(double half_power_semi_angle_rad);
  void validate() const;
};

// A photodiode. Invalid values throw std::invalid_argument naming the field.
struct Detector {
  double area_m2 = 1e-4;     // A [m^2], > 0
  double gain = 1.0;         // g: optical filter times concentrator gain, > 0
  double fov_rad = 1.5707963267948966;  // field-of-view semi-angle, in (0, pi/2]
  double noise_w = 0.0;      // N: residual offset added to every reading [W], finite

  // Gain of a non-imaging concentrator of refractive index n: n^2 / sin^2(FoV), times the filter gain.
  static double concentrator_gain(double refractive_index, double fov_rad, double filter_gain = 1.0);
  void validate() const;
};

// Irradiance and incidence angles of one LED -> photodiode link.
struct LinkAngles {
  double bearing = 0.0;     // yaw of the vector photodiode -> LED, world frame, (-pi, pi]
  double irradiance = 0.0;  // phi = wrap(bearing + pi - led_yaw)
  double incidence = 0.0;   // theta = wrap(bearing - pd_yaw)
};

LinkAngles link_angles(double bearing, double led_yaw, double pd_yaw);

// One (emitter, detector) pair: the channel constants and the forward model.
class Channel {
 public:
  // Throws std::invalid_argument when the emitter or detector is invalid.
  Channel(const Emitter& emitter, const Detector& detector);
  // Builds a channel straight from K, m, N and FoV (the `solve` CSV gives these).
  static Channel from_constants(double k, double lambertian_order, double noise_w, double fov_rad);

  double k() const { return k_; }
  double lambertian_order() const { return m_; }
  double noise_w() const { return n_; }
  double fov_rad() const { return fov_; }

  // True when light reaches the detector: |phi| < pi/2 and |theta| < FoV.
  bool admissible(double irradiance, double incidence) const;
  // cos^m(phi) cos(theta) when admissible, else 0.
  double angular_gain(double irradiance, double incidence) const;
  // Received power for a link, or nullopt when no light arrives (inadmissible angles, d <= 0).
  std::optional<double> received_power(double distance_m, const LinkAngles& angles) const;
  // Received power for world positions and boresight yaws of the LED and photodiode.
  std::optional<double> received_power(const Eigen::Vector2d& led_position, double led_yaw,
                                       const Eigen::Vector2d& pd_position, double pd_yaw) const;

 private:
  Channel(double k, double m, double n, double fov) : k_(k), m_(m), n_(n), fov_(fov) {}
  double k_, m_, n_, fov_;
};

}  // namespace v2vlp
