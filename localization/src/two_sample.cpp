#include "v2vlp/localization/two_sample.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp {

const char* to_string(TwoSampleMethod method) {
  switch (method) {
    case TwoSampleMethod::rx_rotation: return "rx_rotation";
    case TwoSampleMethod::tx_rotation: return "tx_rotation";
    case TwoSampleMethod::both_rotation: return "both_rotation";
    case TwoSampleMethod::range_change: return "range_change";
  }
  return "?";
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::ok: return "ok";
    case SolveStatus::degenerate: return "degenerate";
    case SolveStatus::no_solution: return "no_solution";
    case SolveStatus::invalid: return "invalid";
  }
  return "?";
}

namespace {

// |sin(rotation)| below this: the rotation is (a multiple of) pi or zero and the closed forms
// divide by ~0. Far below any dispatcher threshold; it only guards direct calls.
constexpr double kMinSinRotation = 1e-12;
// TOMS 748 stops when the bracket is this many bits of a double wide: the root to ~4 ulp.
constexpr int kRootBits = std::numeric_limits<double>::digits - 2;
constexpr std::uintmax_t kMaxRootIterations = 200;
// Scan points are kept this far (relative to the arc) inside an open arc, where a log-cosine
// is still finite.
constexpr double kArcInset = 1e-12;
// Angular gain cos^m(phi) cos(theta) below which an unfiltered root is a dark point: near a
// vanishing cosine the root itself is located only to ~sqrt(eps), which leaves the gain up to
// ~1e-13; 1e-12 is still 120 dB down any beam, far below any receiver.
constexpr double kMinAngularGain = 1e-12;

TwoSampleSolution make_result(TwoSampleMethod method, SolveStatus status, std::string message) {
  TwoSampleSolution s;
  s.method = method;
  s.status = status;
  s.message = std::move(message);
  return s;
}

bool finite_measurement(const TwoSampleMeasurement& m) {
  return std::isfinite(m.led_yaw1) && std::isfinite(m.pd_yaw1) && std::isfinite(m.rss1_w) &&
         std::isfinite(m.led_yaw2) && std::isfinite(m.pd_yaw2) && std::isfinite(m.rss2_w) &&
         (!m.range_change_m || std::isfinite(*m.range_change_m));
}

// The open interval of bearings [lo, hi] (unwrapped around the first centre) where every
// |wrap(b - centre_i)| < half_width_i. Half-widths are at most pi/2, so the intersection of
// the arcs is one interval and the linear intersection around one centre is exact.
struct Arc {
  double lo, hi;
  bool empty() const { return !(lo < hi); }
};
Arc intersect_arcs(const double* centres, const double* half_widths, int n) {
  const double c0 = centres[0];
  Arc arc{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (int i = 0; i < n; ++i) {
    const double c = c0 + wrap_pi(centres[i] - c0);
    arc.lo = std::max(arc.lo, c - half_widths[i]);
    arc.hi = std::min(arc.hi, c + half_widths[i]);
  }
  return arc;
}

// Root of f in [a, b] with f(a), f(b) of opposite signs (or one of them zero).
template <class F>
double refine_root(F f, double a, double b, double fa, double fb) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  std::uintmax_t iterations = kMaxRootIterations;
  const auto r = boost::math::tools::toms748_solve(f, a, b, fa, fb,
                                                   boost::math::tools::eps_tolerance<double>(kRootBits), iterations);
  return 0.5 * (r.first + r.second);
}

// The root of a strictly concave h on one side of its maximum, between `outer` (h < 0: towards
// the end of the arc) and `inner` (h > 0: the maximum), from `guess`; hs(b) gives {h(b), h'(b)}.
// The tangent lies above a concave function, so a Newton step from the outer side of the root
// lands short of it, on the outer side again: the iterates close in monotonically, quadratically
// near the root, and a guess on the inner side overshoots once onto the outer side. A step that
// leaves the bracket (only an overshoot past the arc's end can) is replaced by bisection. Stops
// when a step is below kNewtonTol of the bearing (or 1 rad). Boost's newton_raphson_iterate is
// not used: it raises an error (throws) when it judges the bracket lost.
constexpr double kNewtonTol = 4.0 * std::numeric_limits<double>::epsilon();
template <class F>
double concave_branch_root(F hs, double outer, double inner, double guess) {
  // A guess that is not a number starts at the bracket's middle; a value that is not a number
  // (not expected inside the arc) moves no bound and gets a bisection.
  double x = std::isfinite(guess) ? std::clamp(guess, std::min(outer, inner), std::max(outer, inner)) : 0.5 * (outer + inner);
  for (std::uintmax_t i = 0; i < kMaxRootIterations; ++i) {
    const auto [f, slope] = hs(x);
    if (f == 0.0) return x;
    if (f < 0.0) outer = x;
    else if (f > 0.0) inner = x;
    const double step = -f / slope, tol = kNewtonTol * std::max(1.0, std::abs(x));
    // A step this small is rounding (it may land on a bound: the root is there).
    if (std::abs(step) <= tol) return x + step;
    double next = x + step;
    if (!(std::min(outer, inner) < next && next < std::max(outer, inner))) next = 0.5 * (outer + inner);
    if (std::abs(inner - outer) <= tol) return next;
    x = next;
  }
  return x;
}

// Every root of f on [a, b] found by scanning n sub-intervals for sign changes; a local minimum
// of |f| between two samples of one sign is also searched (Brent), so that two roots closer than
// one sub-interval are still found when f dips through zero between samples.
template <class F>
std::vector<double> all_roots(F f, double a, double b, int n) {
  std::vector<double> roots;
  std::vector<double> x(n + 1), y(n + 1);
  for (int i = 0; i <= n; ++i) {
    x[i] = a + (b - a) * i / n;
    y[i] = f(x[i]);
  }
  auto push_unique = [&](double r) {
    if (roots.empty() || std::abs(r - roots.back()) > 4.0 * std::numeric_limits<double>::epsilon() * (1.0 + std::abs(r)))
      roots.push_back(r);
  };
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y[i]) || !std::isfinite(y[i + 1])) continue;
    if (y[i] == 0.0) {
      push_unique(x[i]);
      continue;
    }
    if ((y[i] < 0.0) != (y[i + 1] < 0.0)) {
      if (y[i + 1] != 0.0) push_unique(refine_root(f, x[i], x[i + 1], y[i], y[i + 1]));
      continue;
    }
    // Same sign at i and i+1: look for a dip towards zero around a local minimum of |f|.
    if (i >= 1 && std::isfinite(y[i - 1]) && (y[i - 1] < 0.0) == (y[i] < 0.0) && std::abs(y[i]) <= std::abs(y[i - 1]) &&
        std::abs(y[i]) <= std::abs(y[i + 1])) {
      const double sign = y[i] < 0.0 ? -1.0 : 1.0;
      const auto g = [&](double t) { return sign * f(t); };
      const auto [t_min, g_min] = boost::math::tools::brent_find_minima(g, x[i - 1], x[i + 1], kRootBits / 2);
      if (g_min < 0.0) {
        // f crosses zero twice around t_min: once on each side.
        const double f_min = f(t_min);
        push_unique(refine_root(f, x[i - 1], t_min, y[i - 1], f_min));
        push_unique(refine_root(f, t_min, x[i + 1], f_min, y[i + 1]));
      }
    }
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

TwoSampleSolution with_status(TwoSampleSolution s, SolveStatus status, const char* message) {
  s.status = status;
  s.message = message;
  return s;
}

// ln((P1 - N) / (P2 - N)) to full precision: log1p of the difference when the readings are
// close (the ratio itself would round to 1), the plain ratio when they are not (log1p near -1
// would cancel).
double log_ratio(double p1, double p2, double q1, double q2) {
  const double x = (p1 - p2) / q2;
  return std::abs(x) < 0.5 ? std::log1p(x) : std::log(q1 / q2);
}

// Power over the whole circle: the "mathematically possible" roots of seed 000 Fig. 7 use the
// polynomial form, c^m for integer m (even m: positive); non-integer m extends it by sign(c) |c|^m.
double signed_pow(double c, double m) {
  return m == std::floor(m) ? std::pow(c, m) : std::copysign(std::pow(std::abs(c), m), c);
}

}  // namespace

TwoSampleSolver::TwoSampleSolver(const Channel& channel) : TwoSampleSolver(channel, Options{}) {}

TwoSampleSolver::TwoSampleSolver(const Channel& channel, const Options& options) : channel_(channel), options_(options) {
  if (!(std::isfinite(options.rotation_threshold_rad) && options.rotation_threshold_rad >= 0.0 &&
        options.rotation_threshold_rad < kPi / 2))
    throw std::invalid_argument("TwoSampleSolver::Options::rotation_threshold_rad must be in [0, pi/2)");
  if (!(std::isfinite(options.min_range_m) && options.min_range_m >= 0.0))
    throw std::invalid_argument("TwoSampleSolver::Options::min_range_m must be finite and >= 0");
  if (!(options.max_range_m > options.min_range_m))
    throw std::invalid_argument("TwoSampleSolver::Options::max_range_m must be > min_range_m");
  if (options.scan_intervals < 8 || options.scan_intervals > 1'000'000)
    throw std::invalid_argument("TwoSampleSolver::Options::scan_intervals must be in [8, 1e6]");
}

TwoSampleCandidate TwoSampleSolver::make_candidate(double bearing, double range, const TwoSampleMeasurement& m) const {
  TwoSampleCandidate c;
  c.bearing_rad = wrap_pi(bearing);
  c.range_m = range;
  c.position = range * Eigen::Vector2d(std::cos(c.bearing_rad), std::sin(c.bearing_rad));
  c.angles1 = link_angles(c.bearing_rad, m.led_yaw1, m.pd_yaw1);
  c.angles2 = link_angles(c.bearing_rad, m.led_yaw2, m.pd_yaw2);
  return c;
}

TwoSampleSolution TwoSampleSolver::solve(const TwoSampleMeasurement& m) const {
  if (!finite_measurement(m))
    return make_result(TwoSampleMethod::rx_rotation, SolveStatus::invalid, "a heading, RSS or range change is not finite");
  const bool rx_turned = std::abs(angle_diff(m.pd_yaw1, m.pd_yaw2)) > options_.rotation_threshold_rad;
  const bool tx_turned = std::abs(angle_diff(m.led_yaw1, m.led_yaw2)) > options_.rotation_threshold_rad;
  if (m.range_change_m && *m.range_change_m != 0.0) {
    if (rx_turned || tx_turned)
      return make_result(TwoSampleMethod::range_change, SolveStatus::degenerate,
                         "both the range and an orientation changed: no two-sample method applies");
    return solve_range_change(m);
  }
  if (rx_turned && tx_turned) return solve_both_rotation(m);
  if (rx_turned) return solve_rx_rotation(m);
  if (tx_turned) return solve_tx_rotation(m);
  return make_result(TwoSampleMethod::range_change, SolveStatus::degenerate,
                     m.range_change_m ? "no rotation above the threshold and a zero range change: nothing changed"
                                      : "no rotation above the threshold and no range change given");
}

// Shared tail of the two closed forms: range from sample 1, then the physical filters.
// The closed forms give exactly one root, so roots_before_filters is 1.
static TwoSampleSolution finish_closed_form(TwoSampleSolution s, const TwoSampleCandidate& c, const Channel& ch,
                                            const TwoSampleSolver::Options& o) {
  s.roots_before_filters = 1;
  const bool inside = ch.admissible(c.angles1.irradiance, c.angles1.incidence) &&
                      ch.admissible(c.angles2.irradiance, c.angles2.incidence);
  if (!inside) {
    s.status = SolveStatus::no_solution;
    s.message = "the only solution lies outside the LED's hemisphere or the photodiode's field of view";
    return s;
  }
  if (!(std::isfinite(c.range_m) && c.range_m >= o.min_range_m && c.range_m <= o.max_range_m)) {
    s.status = SolveStatus::no_solution;
    s.message = "the only solution's range is outside [min_range_m, max_range_m]";
    return s;
  }
  s.status = SolveStatus::ok;
  s.candidates.push_back(c);
  return s;
}

TwoSampleSolution TwoSampleSolver::solve_rx_rotation(const TwoSampleMeasurement& m) const {
  auto s = make_result(TwoSampleMethod::rx_rotation, SolveStatus::invalid, "");
  if (!finite_measurement(m)) return with_status(std::move(s), SolveStatus::invalid, "a heading or RSS is not finite");
  const double n = channel_.noise_w();
  const double q1 = m.rss1_w - n, q2 = m.rss2_w - n;
  if (!(q1 > 0.0 && q2 > 0.0)) return with_status(std::move(s), SolveStatus::degenerate, "RSS at or below the noise offset N");
  const double delta = angle_diff(m.pd_yaw1, m.pd_yaw2);
  const double sd = std::sin(delta);
  if (std::abs(sd) < kMinSinRotation)
    return with_status(std::move(s), SolveStatus::degenerate, "the photodiode did not rotate (sin(delta) ~ 0)");
  // tan(theta1) = (1 - r cos delta) / (r sin delta), with 1 - r cos(delta) written as
  // (1 - r) + 2 r sin^2(delta/2) and 1 - r = (P2 - P1)/(P2 - N): no cancellation for small delta.
  const double r = q1 / q2;
  const double sh = std::sin(0.5 * delta);
  const double num = (m.rss2_w - m.rss1_w) / q2 + 2.0 * r * sh * sh;
  const double theta1 = std::atan(num / (r * sd));
  const double bearing = m.pd_yaw1 + theta1;
  const double phi1 = wrap_pi(bearing + kPi - m.led_yaw1);
  const double gain = channel_.angular_gain(phi1, theta1);
  TwoSampleMeasurement fixed_led = m;
  fixed_led.led_yaw2 = m.led_yaw1;  // the model of this method: the LED did not turn
  const double range = gain > 0.0 ? std::sqrt(channel_.k() * gain / q1) : 0.0;
  return finish_closed_form(std::move(s), make_candidate(bearing, range, fixed_led), channel_, options_);
}

TwoSampleSolution TwoSampleSolver::solve_tx_rotation(const TwoSampleMeasurement& m) const {
  auto s = make_result(TwoSampleMethod::tx_rotation, SolveStatus::invalid, "");
  if (!finite_measurement(m)) return with_status(std::move(s), SolveStatus::invalid, "a heading or RSS is not finite");
  const double n = channel_.noise_w();
  const double q1 = m.rss1_w - n, q2 = m.rss2_w - n;
  if (!(q1 > 0.0 && q2 > 0.0)) return with_status(std::move(s), SolveStatus::degenerate, "RSS at or below the noise offset N");
  const double e = angle_diff(m.led_yaw1, m.led_yaw2);
  const double se = std::sin(e);
  if (std::abs(se) < kMinSinRotation)
    return with_status(std::move(s), SolveStatus::degenerate, "the LED did not rotate (sin(e) ~ 0)");
  // tan(phi1) = (r^(-1/m) - cos e) / sin e, with r^(-1/m) - cos e = expm1(-ln(r)/m) + 2 sin^2(e/2)
  // with ln r from log_ratio().
  const double mm = channel_.lambertian_order();
  const double log_r = log_ratio(m.rss1_w, m.rss2_w, q1, q2);
  const double she = std::sin(0.5 * e);
  const double num = std::expm1(-log_r / mm) + 2.0 * she * she;
  const double phi1 = std::atan(num / se);
  const double bearing = phi1 + m.led_yaw1 - kPi;
  const double theta1 = wrap_pi(bearing - m.pd_yaw1);
  const double gain = channel_.angular_gain(phi1, theta1);
  TwoSampleMeasurement fixed_pd = m;
  fixed_pd.pd_yaw2 = m.pd_yaw1;  // the model of this method: the photodiode did not turn
  const double range = gain > 0.0 ? std::sqrt(channel_.k() * gain / q1) : 0.0;
  return finish_closed_form(std::move(s), make_candidate(bearing, range, fixed_pd), channel_, options_);
}

TwoSampleSolution TwoSampleSolver::solve_both_rotation(const TwoSampleMeasurement& m) const {
  auto s = make_result(TwoSampleMethod::both_rotation, SolveStatus::invalid, "");
  if (!finite_measurement(m)) return with_status(std::move(s), SolveStatus::invalid, "a heading or RSS is not finite");
  const double n = channel_.noise_w();
  const double q1 = m.rss1_w - n, q2 = m.rss2_w - n;
  if (!(q1 > 0.0 && q2 > 0.0)) return with_status(std::move(s), SolveStatus::degenerate, "RSS at or below the noise offset N");
  const double e = angle_diff(m.led_yaw1, m.led_yaw2);
  const double delta = angle_diff(m.pd_yaw1, m.pd_yaw2);
  if (std::abs(std::sin(e)) < kMinSinRotation && std::abs(std::sin(delta)) < kMinSinRotation)
    return with_status(std::move(s), SolveStatus::degenerate, "neither the LED nor the photodiode rotated");
  const double mm = channel_.lambertian_order();
  const double k = channel_.k();

  std::vector<double> roots;
  if (options_.physical_filters) {
    // Bearings where both cosines of both samples are positive (front hemispheres); the FoV is
    // a filter applied afterwards, so roots_before_filters counts the hemisphere roots.
    const double centres[4] = {m.led_yaw1 - kPi, m.led_yaw2 - kPi, m.pd_yaw1, m.pd_yaw2};
    const double half[4] = {kPi / 2, kPi / 2, kPi / 2, kPi / 2};
    const Arc arc = intersect_arcs(centres, half, 4);
    if (arc.empty())
      return with_status(std::move(s), SolveStatus::no_solution, "no bearing faces both LED and photodiode at both samples");
    // ln of both sides: well scaled, and -> +-inf at the ends of the open arc.
    const double ln_q1_q2 = log_ratio(m.rss1_w, m.rss2_w, q1, q2);
    const auto h = [&](double b) {
      const double c_phi1 = std::cos(b + kPi - m.led_yaw1), c_phi2 = std::cos(b + kPi - m.led_yaw2);
      const double c_th1 = std::cos(b - m.pd_yaw1), c_th2 = std::cos(b - m.pd_yaw2);
      return ln_q1_q2 + mm * (std::log(c_phi2) - std::log(c_phi1)) + std::log(c_th2) - std::log(c_th1);
    };
    const double inset = kArcInset * (arc.hi - arc.lo);
    roots = all_roots(h, arc.lo + inset, arc.hi - inset, options_.scan_intervals);
  } else {
    const auto f = [&](double b) {
      return q1 * signed_pow(std::cos(b + kPi - m.led_yaw2), mm) * std::cos(b - m.pd_yaw2) -
             q2 * signed_pow(std::cos(b + kPi - m.led_yaw1), mm) * std::cos(b - m.pd_yaw1);
    };
    roots = all_roots(f, -kPi, kPi, 2 * options_.scan_intervals);
    if (roots.size() >= 2 && std::abs(roots.front() + kPi) < 1e-12 && std::abs(roots.back() - kPi) < 1e-12) roots.pop_back();
  }
  s.roots_before_filters = static_cast<int>(roots.size());

  for (double b : roots) {
    const double phi1 = wrap_pi(b + kPi - m.led_yaw1), th1 = wrap_pi(b - m.pd_yaw1);
    const double g1 = signed_pow(std::cos(phi1), mm) * std::cos(th1);
    // g1 < 0: an imaginary range, not a real solution. Over the whole circle (no filters) there
    // are also roots where a cosine vanishes in both terms of the equation: the light is dark
    // at both samples, the range is 0 and the sign of g1 is rounding. Neither is a position.
    if (!(g1 > (options_.physical_filters ? 0.0 : kMinAngularGain))) continue;
    const double range = std::sqrt(k * g1 / q1);
    if (!std::isfinite(range)) continue;  // K g1 / q1 overflowed (a subnormal reading): no position
    const auto c = make_candidate(b, range, m);
    if (options_.physical_filters) {
      if (!channel_.admissible(c.angles1.irradiance, c.angles1.incidence) ||
          !channel_.admissible(c.angles2.irradiance, c.angles2.incidence))
        continue;
      if (!(range >= options_.min_range_m && range <= options_.max_range_m)) continue;
    }
    s.candidates.push_back(c);
  }
  // Preferred first: the candidate whose worst angle is deepest inside its limit. A solution at
  // the edge of a beam needs an extreme geometry and is the first to vanish under noise.
  const double fov = channel_.fov_rad();
  const auto edge_margin = [&](const TwoSampleCandidate& c) {
    return std::max({std::abs(c.angles1.irradiance) / (kPi / 2), std::abs(c.angles2.irradiance) / (kPi / 2),
                     std::abs(c.angles1.incidence) / fov, std::abs(c.angles2.incidence) / fov});
  };
  std::stable_sort(s.candidates.begin(), s.candidates.end(),
                   [&](const auto& a, const auto& b) { return edge_margin(a) < edge_margin(b); });
  if (s.candidates.empty()) {
    s.status = SolveStatus::no_solution;
    s.message = std::to_string(roots.size()) + " root(s), none passes the physical filters";
  } else {
    s.status = SolveStatus::ok;
  }
  return s;
}

// The bearings facing both the LED (yaw led_yaw) and the photodiode (pd_yaw), inset from the
// ends, and where on them the angular gain peaks. ln g(b) = m ln cos(phi) + ln cos(theta) is
// strictly concave: one maximum, so a level has at most two roots, one on each side of it (the
// mirror pair). Its slope -m tan(phi) - tan(theta) is strictly decreasing and +inf/-inf at the
// ends of the arc. nullopt when no bearing faces both.
std::optional<TwoSampleSolver::GainPeak> TwoSampleSolver::gain_peak(double led_yaw, double pd_yaw) const {
  const double centres[2] = {led_yaw - kPi, pd_yaw};
  const double half[2] = {kPi / 2, kPi / 2};
  const Arc arc = intersect_arcs(centres, half, 2);
  if (arc.empty()) return std::nullopt;
  const double inset = kArcInset * (arc.hi - arc.lo);
  GainPeak p;
  p.lo = arc.lo + inset;
  p.hi = arc.hi - inset;
  const double mm = channel_.lambertian_order();
  const auto slope = [&](double b) { return -mm * std::tan(b + kPi - led_yaw) - std::tan(b - pd_yaw); };
  const double s_lo = slope(p.lo), s_hi = slope(p.hi);
  p.bearing = (s_lo > 0.0 && s_hi < 0.0) ? refine_root(slope, p.lo, p.hi, s_lo, s_hi) : (s_lo <= 0.0 ? p.lo : p.hi);
  const double c_phi = std::cos(p.bearing + kPi - led_yaw), c_theta = std::cos(p.bearing - pd_yaw);
  p.log_gain = mm * std::log(c_phi) + std::log(c_theta);
  p.curvature = mm / (c_phi * c_phi) + 1.0 / (c_theta * c_theta);
  return p;
}

TwoSampleSolver::RangeChangeGeometry TwoSampleSolver::range_change_geometry(const TwoSampleMeasurement& m) const {
  RangeChangeGeometry g;
  g.led_yaw2 = m.led_yaw2;
  g.pd_yaw2 = m.pd_yaw2;
  if (std::isfinite(m.led_yaw2) && std::isfinite(m.pd_yaw2)) g.peak = gain_peak(m.led_yaw2, m.pd_yaw2);
  return g;
}

// The geometry's peak when it is m's (the same sample-2 yaws), else m's own, computed into *own.
const std::optional<TwoSampleSolver::GainPeak>& TwoSampleSolver::peak_for(const TwoSampleMeasurement& m,
                                                                          const RangeChangeGeometry& geometry,
                                                                          std::optional<GainPeak>* own) const {
  if (geometry.led_yaw2 == m.led_yaw2 && geometry.pd_yaw2 == m.pd_yaw2) return geometry.peak;
  *own = gain_peak(m.led_yaw2, m.pd_yaw2);
  return *own;
}

TwoSampleSolution TwoSampleSolver::solve_range_change(const TwoSampleMeasurement& m) const {
  return solve_range_change(m, range_change_geometry(m));
}

TwoSampleSolution TwoSampleSolver::solve_range_change(const TwoSampleMeasurement& m,
                                                      const RangeChangeGeometry& geometry) const {
  auto s = make_result(TwoSampleMethod::range_change, SolveStatus::invalid, "");
  if (!finite_measurement(m)) return with_status(std::move(s), SolveStatus::invalid, "a heading, RSS or range change is not finite");
  if (!m.range_change_m) return with_status(std::move(s), SolveStatus::invalid, "range_change_m (eps) is required");
  const double n = channel_.noise_w();
  const double q1 = m.rss1_w - n, q2 = m.rss2_w - n;
  if (!(q1 > 0.0 && q2 > 0.0)) return with_status(std::move(s), SolveStatus::degenerate, "RSS at or below the noise offset N");
  const double eps = *m.range_change_m;
  if (eps == 0.0) return with_status(std::move(s), SolveStatus::degenerate, "zero range change");
  // d2 = eps / (1 - sqrt(q2/q1)), with 1 - sqrt(q2/q1) = ((P1 - P2)/q1) / (1 + sqrt(q2/q1)).
  const double root_ratio = std::sqrt(q2 / q1);
  const double one_minus = ((m.rss1_w - m.rss2_w) / q1) / (1.0 + root_ratio);
  if (one_minus == 0.0)
    return with_status(std::move(s), SolveStatus::degenerate, "equal RSS at both samples: the range change is invisible");
  const double d2 = eps / one_minus;
  const double d1 = d2 - eps;
  if (!(d2 > 0.0 && d1 > 0.0))
    return with_status(std::move(s), SolveStatus::no_solution, "the RSS change contradicts the sign of the range change");
  const double log_target = std::log(q2 * d2 * d2 / channel_.k());  // ln(cos^m(phi) cos(theta))
  std::optional<GainPeak> own;
  const std::optional<GainPeak>& peak = peak_for(m, geometry, &own);
  if (!peak) return with_status(std::move(s), SolveStatus::no_solution, "no bearing faces both the LED and the photodiode");
  const double lo = peak->lo, hi = peak->hi, b_max = peak->bearing;
  const double mm = channel_.lambertian_order();
  // h = ln g - ln(target) and its slope d ln g / db = -m tan(phi) - tan(theta), for Newton.
  const auto h_slope = [&](double b) {
    const double x = b + kPi - m.led_yaw2, y = b - m.pd_yaw2;
    const double cx = std::cos(x), sx = std::sin(x), cy = std::cos(y), sy = std::sin(y);
    return std::pair<double, double>(mm * std::log(cx) + std::log(cy) - log_target, -mm * sx / cx - sy / cy);
  };
  const double h_max = peak->log_gain - log_target;
  // Each root from where a parabola of the peak's curvature falls to the level: the gain is
  // nearly that near its peak, so few Newton steps remain: 5.7 evaluations a root on the urban
  // replay, against TOMS 748's ~15 from the bracket.
  const double reach = std::sqrt(2.0 * std::max(0.0, h_max) / peak->curvature);
  std::vector<double> roots;
  if (h_max == 0.0) {
    roots.push_back(b_max);  // aligned: the mirror pair collapses into one solution
  } else if (h_max > 0.0) {
    if (b_max > lo) {
      const double h_lo = h_slope(lo).first;
      if (h_lo < 0.0) roots.push_back(concave_branch_root(h_slope, lo, b_max, b_max - reach));
    }
    if (b_max < hi) {
      const double h_hi = h_slope(hi).first;
      if (h_hi < 0.0) roots.push_back(concave_branch_root(h_slope, hi, b_max, b_max + reach));
    }
  }
  s.roots_before_filters = static_cast<int>(roots.size());
  for (double b : roots) {
    const auto c = make_candidate(b, d2, m);
    if (!channel_.admissible(c.angles2.irradiance, c.angles2.incidence)) continue;
    if (!(std::isfinite(d2) && d2 >= options_.min_range_m && d2 <= options_.max_range_m)) continue;
    s.candidates.push_back(c);
  }
  std::stable_sort(s.candidates.begin(), s.candidates.end(), [](const auto& a, const auto& b) {
    return std::abs(a.angles2.incidence) < std::abs(b.angles2.incidence);
  });
  if (s.candidates.empty()) {
    s.status = SolveStatus::no_solution;
    s.message = roots.empty() ? "the RSS is higher than any bearing allows at this range"
                              : "no mirror solution passes the physical filters";
  } else {
    s.status = SolveStatus::ok;
  }
  return s;
}

std::optional<double> TwoSampleSolver::max_range_change(const TwoSampleMeasurement& m) const {
  return max_range_change(m, range_change_geometry(m));
}

std::optional<double> TwoSampleSolver::max_range_change(const TwoSampleMeasurement& m,
                                                        const RangeChangeGeometry& geometry) const {
  // What the edge depends on: both readings and sample 2's yaws (the solve's own orientation).
  if (!(std::isfinite(m.rss1_w) && std::isfinite(m.rss2_w) && std::isfinite(m.led_yaw2) && std::isfinite(m.pd_yaw2)))
    return std::nullopt;
  const double n = channel_.noise_w();
  const double q1 = m.rss1_w - n, q2 = m.rss2_w - n;
  if (!(q1 > 0.0 && q2 > 0.0)) return std::nullopt;
  const double one_minus = ((m.rss1_w - m.rss2_w) / q1) / (1.0 + std::sqrt(q2 / q1));
  if (one_minus == 0.0) return std::nullopt;
  std::optional<GainPeak> own;
  const std::optional<GainPeak>& peak = peak_for(m, geometry, &own);
  if (!peak) return std::nullopt;
  // A solution exists while ln(q2 d2^2 / K) <= ln g(b_max), i.e. d2 <= sqrt(K g(b_max) / q2).
  return std::sqrt(channel_.k() * std::exp(peak->log_gain) / q2) * one_minus;
}

}  // namespace v2vlp
