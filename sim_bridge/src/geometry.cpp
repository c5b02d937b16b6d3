#include "v2vlp/sim_bridge/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace v2vlp::sim_bridge {

bool segment_intersects(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Footprint& footprint) {
  // Liang-Barsky: clip the parametric segment p(t) = a' + t (b' - a'), t in [0, 1], against
  // the axis-aligned rectangle in the footprint's frame.
  const Eigen::Vector2d p0 = footprint.pose.to_body(a);
  const Eigen::Vector2d d = footprint.pose.to_body(b) - p0;
  const double half[2] = {0.5 * footprint.length_m, 0.5 * footprint.width_m};
  double t0 = 0.0, t1 = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = -half[axis] - p0[axis], hi = half[axis] - p0[axis];
    if (d[axis] == 0.0) {
      if (lo > 0.0 || hi < 0.0) return false;  // parallel and outside this slab
      continue;
    }
    double ta = lo / d[axis], tb = hi / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

UniformGrid::UniformGrid(double cell_size_m) : cell_(cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m))
    throw std::invalid_argument("UniformGrid: cell_size_m must be finite and > 0, got " + std::to_string(cell_size_m));
}

std::pair<std::int64_t, std::int64_t> UniformGrid::cell_of(const Eigen::Vector2d& p) const {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_))};
}

void UniformGrid::insert(const Eigen::Vector2d& point, std::uint32_t index) {
  const auto [i, j] = cell_of(point);
  cells_[key(i, j)].push_back(index);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_range_grid(
    const std::vector<Eigen::Vector2d>& points, double range_m) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (points.empty()) return pairs;
  UniformGrid grid(range_m > 0.0 ? range_m : 1.0);
  for (std::uint32_t i = 0; i < points.size(); ++i) grid.insert(points[i], i);
  const Eigen::Vector2d r(range_m, range_m);
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    grid.for_each_in_box(points[i] - r, points[i] + r, [&](std::uint32_t j) {
      if (j > i && (points[j] - points[i]).norm() <= range_m) pairs.emplace_back(i, j);
    });
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_range_brute_force(
    const std::vector<Eigen::Vector2d>& points, double range_m) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    for (std::uint32_t j = i + 1; j < points.size(); ++j)
      if ((points[j] - points[i]).norm() <= range_m) pairs.emplace_back(i, j);
  return pairs;
}

}  // namespace v2vlp::sim_bridge
