#pragma once
// Characterization of a light link (seed 000, Section 7.1): the Lambertian order m of the LED
// and the product A*g (detector area times filter/concentrator gain) of the photodiode, fitted
// by least squares over many calibration readings.
//
// Both fits use the measurement model of channel.hpp,
//   P - N = P_t A g (m + 1) / (2 pi) * cos^m(phi) cos(theta) / d^2,
// and minimise the squared residuals of the readings in watts (the maximum-likelihood fit
// when the reading noise is additive white Gaussian). The seed's Eq. 22 (m from the ratio of
// two readings) and Eq. 23 (A*g from one reading) are the one- and two-sample special cases.
// Eq. 23 as printed omits P_t and the offset N and inverts P_r; the fit here derives from the
// model instead: A g = 2 pi d^2 (P_r - N) / (P_t (m + 1) cos^m(phi) cos(theta)).
//
// The fits never throw on measurement data: too few samples, angles that carry no information
// and non-finite or out-of-range sample values are statuses in the result.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace v2vlp {

enum class FitStatus {
  ok,                  // estimate (and, with spare samples, its standard error) available
  not_enough_samples,  // fewer samples than parameters (or none above the noise offset)
  degenerate_geometry, // the samples' angles carry no information on the parameter
  nonphysical,         // the best fit is outside the physical range (m <= 0 or A*g <= 0)
  invalid,             // a sample value is non-finite or out of range (message names it)
};

const char* to_string(FitStatus status);

// One reading of an angular sweep: the LED is turned to a known irradiance angle phi while
// the photodiode, at a fixed distance, keeps a known incidence angle theta (0 when aligned).
// Readings of one series share distance and LED power, which need not be known: each series
// gets its own scale factor, and only the shape cos^m(phi) cos(theta) is fitted.
struct OrderSample {
  std::string series;         // samples with equal series share distance and power
  double irradiance_rad = 0;  // phi, |phi| < pi/2
  double incidence_rad = 0;   // theta, |theta| < pi/2
  double rss_w = 0;           // reading [W]
  double noise_w = 0;         // the detector's offset N [W] (dark reading)
};

// One reading at a known distance and known angles (aligned: both 0) with a known LED power.
struct GainSample {
  double distance_m = 0;      // > 0
  double irradiance_rad = 0;  // |phi| < pi/2
  double incidence_rad = 0;   // |theta| < pi/2
  double rss_w = 0;           // reading [W]
  double tx_power_w = 0;      // optical power P_t [W], > 0
  double noise_w = 0;         // N [W]
};

struct FitResult {
  FitStatus status = FitStatus::invalid;
  double estimate = std::numeric_limits<double>::quiet_NaN();
  // One standard deviation of the estimate from the residual scatter and the Jacobian,
  // sigma^2 (J^T J)^-1; NaN when there are no spare samples (samples == parameters).
  double std_error = std::numeric_limits<double>::quiet_NaN();
  double rms_residual_w = std::numeric_limits<double>::quiet_NaN();  // RMS of reading - fitted [W]
  double rms_relative_residual = std::numeric_limits<double>::quiet_NaN();  // RMS of (reading - fitted) / (fitted - N)
  std::size_t samples = 0;  // samples that took part in the fit
  std::size_t groups = 0;   // series of the order fit (1 for the gain fit)
  // Fitted reading (model + N) for each input sample, in input order; NaN for samples that
  // did not take part (an order series with a single angle) or when the fit failed.
  std::vector<double> fitted_w;
  std::string message;  // why, when status != ok; notes (e.g. excluded series) otherwise
};

struct OrderFitOptions {
  // Two angles whose ln(cos(phi)) differ by less than this count as one angle: they cannot
  // separate m from the series scale. 1e-9 is ~2e-5 deg next to 0 deg and ~6e-8 deg at
  // 60 deg — below any goniometer's resolution, so only true repeats (or the mirror pair
  // +phi/-phi, which has the same cosine) fall under it.
  double min_log_cos_spread = 1e-9;
  // Gauss-Newton stops when the relative change of m falls below this (a few ulps above
  // double rounding) or after max_iterations.
  double relative_step_tolerance = 1e-14;
  int max_iterations = 100;
};

// Fits m from angular sweeps. The starting value is the log-linear least-squares fit
// ln(P - N) = ln C_s + m ln cos(phi) + ln cos(theta) over the readings above N (Eq. 22 for
// many samples); Gauss-Newton on the readings in watts then refines m and every C_s.
// Series whose samples all share one angle are left out (message says how many).
FitResult fit_lambertian_order(const std::vector<OrderSample>& samples, const OrderFitOptions& options = {});

// Fits A*g [m^2] from readings at known distances and angles, given the Lambertian order
// (from fit_lambertian_order or a datasheet). Linear least squares: A g = sum(x y) / sum(x^2),
// x the model reading for A g = 1 (Channel::received_power), y = P - N.
FitResult fit_area_gain(const std::vector<GainSample>& samples, double lambertian_order);

}  // namespace v2vlp
