#pragma once
// Summary statistics of position errors.
//
// Percentiles: linear interpolation between order statistics (Hyndman & Fan's definition 7,
// numpy's default "linear"): for n sorted values x_0 <= ... <= x_{n-1} and p in [0, 1],
// h = (n - 1) * p, and the percentile is x_floor(h) + (h - floor(h)) * (x_floor(h)+1 - x_floor(h)).
// So the median of an even count is the mean of the two middle values, p = 0 is the minimum
// and p = 1 the maximum.

#include <cstddef>
#include <optional>
#include <vector>

namespace v2vlp::evaluation {

// `sorted` ascending and non-empty; p in [0, 1]. Throws std::invalid_argument otherwise.
double percentile_sorted(const std::vector<double>& sorted, double p);
// Sorts a copy. Throws std::invalid_argument on an empty input, a non-finite value or p outside [0, 1].
double percentile(std::vector<double> values, double p);

struct ErrorStats {
  std::size_t count = 0;
  // nullopt when count == 0
  std::optional<double> median_m, p95_m, rmse_m, mean_m, max_m;
};

// errors: finite, >= 0 (throws std::invalid_argument otherwise).
ErrorStats error_stats(std::vector<double> errors);

// The median, or nullopt for an empty input.
std::optional<double> median_or_null(std::vector<double> values);

}  // namespace v2vlp::evaluation
