#pragma once
// Issue 6's targets ("measured by `v2vlp demo`, urban scenario, night, links within 10 m"),
// checked on one evaluated run: every figure comes from the `near` subset (true range <=
// near_range_m) of the `window` method.
//
//  - single fleet, night: coverage >= 0.8, median <= 0.10 m, p95 <= 0.30 m, median at least
//    3x lower than the best two-sample method's (the lowest near median among rx_rotation,
//    tx_rotation, both_rotation, range_change with at least kMinComparisonPoses near poses)
//    and at least 10x lower than gnss_diff's (also with at least kMinComparisonPoses);
//  - multiface fleet, night: coverage >= 0.8, median <= 0.02 m, p95 <= 0.06 m;
//  - multiface fleet, day: median <= 0.05 m (the only figure the issue sets by day);
//  - both fleets, night: the chosen candidate is the true one in >= 99% of outputs
//    (candidate_correct_share).
// A figure that cannot be computed (no near poses, no links.csv, no comparison method with
// enough poses, no candidate_correct column) is "not measured", never a pass. Another fleet,
// or the single fleet by day, has no targets (an empty list). Which scenario is checked is
// the caller's choice: the targets are for `urban`.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "v2vlp/evaluation/evaluate.hpp"

namespace v2vlp::evaluation {

enum class Lighting { night, day };
const char* to_string(Lighting lighting);

// A comparison method's median over fewer near poses than this is too noisy to compare
// against: 10 poses put the median between the 3rd and 8th order statistics with ~90%
// probability (binomial), which is as coarse as a ratio target can bear.
constexpr std::size_t kMinComparisonPoses = 10;

enum class Verdict { pass, fail, not_measured };
const char* to_string(Verdict verdict);

struct Target {
  std::string name;         // short key: "coverage", "median_m", "p95_m", "median_ratio_two_sample", ...
  std::string description;  // one line for the report
  bool at_least = false;    // true: value >= threshold passes; false: value <= threshold passes
  double threshold = 0.0;
  std::optional<double> value;  // nullopt: not measured
  Verdict verdict = Verdict::not_measured;
  std::string detail;  // how the value came about (e.g. which two-sample method), or why it is missing
};

struct TargetsCheck {
  std::string scenario, fleet;
  Lighting lighting = Lighting::night;
  std::string method = "window";  // the method checked, on its near subset
  double near_range_m = 0.0;
  std::vector<Target> targets;  // empty: the issue sets no targets for this fleet and lighting
  std::size_t passed() const;
  std::size_t failed() const;
  std::size_t not_measured() const;
};

// The targets of run.fleet under `lighting`, measured on run's near subsets; `options` are
// those the run was evaluated with (their near_range_m labels the check).
TargetsCheck check_targets(const RunResult& run, Lighting lighting, const Options& options);

}  // namespace v2vlp::evaluation
