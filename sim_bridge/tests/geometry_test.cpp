#include "v2vlp/sim_bridge/geometry.hpp"

#include <gtest/gtest.h>

#include <random>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp::sim_bridge {
namespace {

Footprint car_at(double x, double y, double yaw) {
  Footprint f;
  f.pose.position = {x, y};
  f.pose.yaw = yaw;
  f.length_m = 4.0;
  f.width_m = 2.0;
  return f;
}

TEST(SegmentIntersects, IsTrueForASegmentThroughTheRectangle) {
  EXPECT_TRUE(segment_intersects({-10, 0}, {10, 0}, car_at(0, 0, 0)));
  EXPECT_TRUE(segment_intersects({0, -10}, {0, 10}, car_at(0, 0, 0)));
  EXPECT_TRUE(segment_intersects({-10, 0.99}, {10, 0.99}, car_at(0, 0, 0)));  // inside the 1 m half-width
}

TEST(SegmentIntersects, IsFalseForASegmentPassingBeside) {
  EXPECT_FALSE(segment_intersects({-10, 1.01}, {10, 1.01}, car_at(0, 0, 0)));
  EXPECT_FALSE(segment_intersects({-10, 0}, {-2.01, 0}, car_at(0, 0, 0)));  // ends before the rear
  EXPECT_FALSE(segment_intersects({-10, 5}, {10, 5.1}, car_at(0, 0, 0)));
}

TEST(SegmentIntersects, FollowsTheRectanglesRotation) {
  // Rotated by 90 deg the car is 2 m wide along x: a line at x = 1.5 misses it, y = 1.5 hits.
  EXPECT_FALSE(segment_intersects({1.5, -10}, {1.5, 10}, car_at(0, 0, kPi / 2)));
  EXPECT_TRUE(segment_intersects({-10, 1.5}, {10, 1.5}, car_at(0, 0, kPi / 2)));
  // At 45 deg the corner (2, 1) rotated reaches x = (2 - 1)/sqrt2 ~ 0.71, y = 2.12.
  EXPECT_TRUE(segment_intersects({-10, 2.0}, {10, 2.0}, car_at(0, 0, kPi / 4)));
  EXPECT_FALSE(segment_intersects({-10, 2.2}, {10, 2.2}, car_at(0, 0, kPi / 4)));
}

TEST(SegmentIntersects, CountsASegmentEndingInsideAndADegenerateSegment) {
  EXPECT_TRUE(segment_intersects({-10, 0}, {0, 0}, car_at(0, 0, 0)));
  EXPECT_TRUE(segment_intersects({0.5, 0.5}, {0.5, 0.5}, car_at(0, 0, 0)));
  EXPECT_FALSE(segment_intersects({5, 5}, {5, 5}, car_at(0, 0, 0)));
}

TEST(UniformGrid, RejectsANonPositiveCell) {
  EXPECT_THROW(UniformGrid(0.0), std::invalid_argument);
  EXPECT_THROW(UniformGrid(-1.0), std::invalid_argument);
  EXPECT_THROW(UniformGrid(NAN), std::invalid_argument);
}

TEST(PairsWithinRange, GridFindsTheSamePairsAsBruteForceOnRandomLayouts) {
  Rng rng(20240601);
  int layouts_with_pairs = 0;
  for (int layout = 0; layout < 300; ++layout) {
    // Layouts from a dense platoon to a sparse city, across the origin (negative cells), with
    // clusters of coincident points and points exactly on cell borders.
    std::uniform_int_distribution<int> count(0, 200);
    std::uniform_real_distribution<double> extent(1.0, 2000.0), range(0.5, 80.0);
    const double e = extent(rng), r = range(rng);
    std::uniform_real_distribution<double> coord(-e, e);
    std::vector<Eigen::Vector2d> pts;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      if (i % 17 == 5 && !pts.empty()) pts.push_back(pts.back());            // a coincident point
      else if (i % 23 == 7) pts.emplace_back(r * std::round(coord(rng) / r), r * 3.0);  // on a cell border
      else pts.emplace_back(coord(rng), coord(rng));
    }
    const auto grid = pairs_within_range_grid(pts, r);
    const auto brute = pairs_within_range_brute_force(pts, r);
    ASSERT_EQ(grid, brute) << "layout " << layout << ", " << pts.size() << " points, range " << r;
    if (!brute.empty()) ++layouts_with_pairs;
  }
  EXPECT_GT(layouts_with_pairs, 100);  // the comparison exercised real pairs, not only empty sets
}

}  // namespace
}  // namespace v2vlp::sim_bridge
