#pragma once
// Angle conventions of v2vlp (see DESIGN.md):
//  - inside the code a direction is a yaw: radians, counter-clockwise from east;
//  - on the wire and in SUMO it is a heading: degrees clockwise from north.
// Convert at the boundary, once, with these functions.

#include <cmath>

namespace v2vlp {

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi]. Exact for inputs already in range.
inline double wrap_pi(double a) {
  if (a > -kPi && a <= kPi) return a;
  double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return w <= -kPi ? w + 2.0 * kPi : w;
}

// Wraps an angle in degrees to [0, 360).
inline double wrap_360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;
}

// Heading (degrees clockwise from north) -> yaw (radians counter-clockwise from east), in (-pi, pi].
inline double heading_deg_to_yaw(double heading_deg) {
  return wrap_pi(kPi / 2.0 - deg_to_rad(heading_deg));
}

// Yaw (radians counter-clockwise from east) -> heading (degrees clockwise from north), in [0, 360).
inline double yaw_to_heading_deg(double yaw) { return wrap_360(90.0 - rad_to_deg(yaw)); }

// Signed shortest rotation from a to b, in (-pi, pi]: wraps across 359 deg -> 1 deg correctly.
inline double angle_diff(double from, double to) { return wrap_pi(to - from); }

// sin and cos of an angle that is usually small (a correction of a heading, its change over a
// few milliseconds): below 0.1 rad their Taylor series to the 7th and 6th order, within 3e-13 of
// the true values and three times cheaper than sin and cos; beyond, std::sin and std::cos.
inline void small_angle_sin_cos(double a, double* s, double* c) {
  if (!(std::abs(a) < 0.1)) {
    *s = std::sin(a);
    *c = std::cos(a);
    return;
  }
  const double a2 = a * a;
  *c = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0));
  *s = a * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0)));
}

}  // namespace v2vlp
