// Percentiles and error statistics against values computed by hand (and by numpy's default,
// np.percentile(..., method="linear"), which the definition follows).
#include "v2vlp/evaluation/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace v2vlp::evaluation {
namespace statistics_test {  // the file's own names: test files share unity batches
namespace {

// The hand values are exact decimals; only the interpolation's double rounding separates them.
constexpr double kRounding = 1e-12;

TEST(Percentile, InterpolatesLinearlyBetweenOrderStatistics) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_NEAR(percentile(v, 0.5), 2.5, kRounding);    // h = 1.5: between 2 and 3
  EXPECT_NEAR(percentile(v, 0.25), 1.75, kRounding);  // h = 0.75
  EXPECT_NEAR(percentile(v, 0.95), 3.85, kRounding);  // h = 2.85: 3 + 0.85 * (4 - 3)
}

TEST(Percentile, OfAnOddCountTheMedianIsTheMiddleValue) {
  EXPECT_DOUBLE_EQ(percentile({5.0, 1.0, 3.0}, 0.5), 3.0);
  EXPECT_NEAR(percentile({0.1, 0.2, 0.4, 0.8, 1.6}, 0.95), 1.44, kRounding);  // h = 3.8: 0.8 + 0.8 * 0.8
}

TEST(Percentile, OfASingleValueIsThatValueAtEveryLevel) {
  for (double p : {0.0, 0.3, 0.5, 0.95, 1.0}) EXPECT_EQ(percentile({7.25}, p), 7.25);
}

TEST(Percentile, RejectsAnEmptyInputALevelOutsideZeroToOneAndNonFiniteValues) {
  EXPECT_THROW(percentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, -0.01), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, 1.01), std::invalid_argument);
  EXPECT_THROW(percentile({1.0}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(percentile({1.0, std::nan("")}, 0.5), std::invalid_argument);
  EXPECT_THROW(percentile({1.0, std::numeric_limits<double>::infinity()}, 0.5), std::invalid_argument);
}

TEST(ErrorStats, GivesCountMedianP95RmseMeanAndMax) {
  const ErrorStats s = error_stats({0.8, 0.1, 1.6, 0.4, 0.2});
  EXPECT_EQ(s.count, 5u);
  EXPECT_NEAR(*s.median_m, 0.4, kRounding);
  EXPECT_NEAR(*s.p95_m, 1.44, kRounding);
  // RMSE = sqrt((0.01 + 0.04 + 0.16 + 0.64 + 2.56) / 5) = sqrt(0.682)
  EXPECT_NEAR(*s.rmse_m, std::sqrt(0.682), kRounding);
  EXPECT_NEAR(*s.mean_m, 3.1 / 5.0, kRounding);
  EXPECT_EQ(*s.max_m, 1.6);
}

TEST(ErrorStats, OfNoErrorsHasCountZeroAndNoNumbers) {
  const ErrorStats s = error_stats({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_FALSE(s.median_m || s.p95_m || s.rmse_m || s.mean_m || s.max_m);
}

TEST(ErrorStats, RejectsNegativeAndNonFiniteErrors) {
  EXPECT_THROW(error_stats({0.1, -0.1}), std::invalid_argument);
  EXPECT_THROW(error_stats({std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace statistics_test
}  // namespace v2vlp::evaluation
