#include "v2vlp/evaluation/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace v2vlp::evaluation {

double percentile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("percentile: no values");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("percentile: p must be in [0, 1]");
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double percentile(std::vector<double> values, double p) {
  for (double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument("percentile: value not finite");
  std::sort(values.begin(), values.end());
  return percentile_sorted(values, p);
}

ErrorStats error_stats(std::vector<double> errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    if (!(std::isfinite(e) && e >= 0.0)) throw std::invalid_argument("error_stats: an error is negative or not finite");
    sum += e;
    sum_sq += e * e;
  }
  std::sort(errors.begin(), errors.end());
  const double n = static_cast<double>(errors.size());
  s.median_m = percentile_sorted(errors, 0.5);
  s.p95_m = percentile_sorted(errors, 0.95);
  s.rmse_m = std::sqrt(sum_sq / n);
  s.mean_m = sum / n;
  s.max_m = errors.back();
  return s;
}

std::optional<double> median_or_null(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  return percentile(std::move(values), 0.5);
}

}  // namespace v2vlp::evaluation
