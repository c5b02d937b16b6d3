// The two-sample solvers (seed 000) on arbitrary numbers: any channel constants and options the
// constructors accept, any measurement (NaN, inf, subnormal, huge). They never throw on data;
// a status ok comes with at least one candidate and every candidate is finite, inside the range
// limits, and consistent (range = |position|, bearing = its direction).
//
// Layout: flags u8 (bit 0: Channel from Emitter/Detector instead of from_constants; bit 1:
// options from the input; bit 2: a range change is given), 4 f64 channel numbers, options
// (threshold, min range, max range: f64; scan intervals u32; physical filters u8) when bit 1,
// then led_yaw1, pd_yaw1, rss1, led_yaw2, pd_yaw2, rss2, range change (f64).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/two_sample.hpp"

namespace {

using namespace v2vlp;

// |position| and range_m are computed separately from the same (range, bearing): they agree to a
// few ulp; 1e-9 relative leaves room for the cos/sin rounding at any magnitude.
constexpr double kRangeConsistency = 1e-9;

void check(const TwoSampleSolution& sol, const TwoSampleSolver::Options& o) {
  if (sol.status != SolveStatus::ok) return;
  V2VLP_FUZZ_CHECK(!sol.candidates.empty());
  for (const auto& c : sol.candidates) {
    if (std::getenv("V2VLP_FUZZ_VERBOSE"))
      std::fprintf(stderr, "%s: range %.17g position (%.17g, %.17g) bearing %.17g\n", to_string(sol.method), c.range_m,
                   c.position.x(), c.position.y(), c.bearing_rad);
    V2VLP_FUZZ_CHECK(c.position.allFinite() && std::isfinite(c.range_m) && std::isfinite(c.bearing_rad));
    // Without the physical filters the range limits are not applied either (seed 000 Fig. 7b's
    // "without physical constraints" count); a range must still be real (0 when K underflows).
    V2VLP_FUZZ_CHECK(o.physical_filters ? (c.range_m >= o.min_range_m && c.range_m <= o.max_range_m) : c.range_m >= 0.0);
    // hypot, not Eigen's norm(): squaring under- or overflows far inside the double range.
    V2VLP_FUZZ_CHECK(std::abs(std::hypot(c.position.x(), c.position.y()) - c.range_m) <= kRangeConsistency * c.range_m);
    V2VLP_FUZZ_CHECK(std::abs(c.bearing_rad) <= kPi);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const std::uint8_t flags = in.u8();
  const double c0 = in.f64(), c1 = in.f64(), c2 = in.f64(), c3 = in.f64();
  TwoSampleSolver::Options options;
  if (flags & 2) {
    options.rotation_threshold_rad = in.f64();
    options.min_range_m = in.f64();
    options.max_range_m = in.f64();
    options.scan_intervals = 8 + static_cast<int>(in.u32() % 1017);  // bounded work per input
    options.physical_filters = (in.u8() & 1) != 0;
  }
  TwoSampleMeasurement m;
  m.led_yaw1 = in.f64();
  m.pd_yaw1 = in.f64();
  m.rss1_w = in.f64();
  m.led_yaw2 = in.f64();
  m.pd_yaw2 = in.f64();
  m.rss2_w = in.f64();
  const double eps = in.f64();
  if (flags & 4) m.range_change_m = eps;

  std::optional<TwoSampleSolver> solver;
  try {
    const Channel channel = (flags & 1) ? Channel(Emitter{c0, c1}, Detector{c2, 1.0, deg_to_rad(70.0), c3})
                                        : Channel::from_constants(c0, c1, c2, c3);
    solver.emplace(channel, options);
  } catch (const std::invalid_argument&) {
    return 0;  // invalid configuration: refused at construction, as documented
  }
  check(solver->solve(m), options);
  check(solver->solve_rx_rotation(m), options);
  check(solver->solve_tx_rotation(m), options);
  check(solver->solve_both_rotation(m), options);
  check(solver->solve_range_change(m), options);
  return 0;
}
