#pragma once
// Planar geometry of the bridge: vehicle footprints for line-of-sight occlusion and a
// uniform grid for neighbour search (pairs within range in O(n) instead of O(n^2)).

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::sim_bridge {

// A vehicle's footprint: the rectangle length x width centred on the pose, long side along the yaw.
struct Footprint {
  Pose2 pose;
  double length_m = 4.5;
  double width_m = 1.8;
};

// True when the closed segment a-b meets the footprint's rectangle (boundary included: a ray
// grazing a car's corner counts as blocked). Works in the rectangle's frame (Liang-Barsky clip).
bool segment_intersects(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Footprint& footprint);

// Uniform grid of square cells over the plane, holding point indices. Cells are hashed, so
// the plane is unbounded and memory follows the number of occupied cells.
class UniformGrid {
 public:
  // Throws std::invalid_argument unless cell_size_m is finite and > 0.
  explicit UniformGrid(double cell_size_m);

  double cell_size_m() const { return cell_; }
  void clear() { cells_.clear(); }
  void insert(const Eigen::Vector2d& point, std::uint32_t index);

  // Calls f(index) for every point inserted into a cell that meets the axis-aligned box
  // [lo, hi]: a superset of the points inside the box; the caller filters exactly.
  template <class F>
  void for_each_in_box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
    const auto [i0, j0] = cell_of(lo);
    const auto [i1, j1] = cell_of(hi);
    for (std::int64_t i = i0; i <= i1; ++i)
      for (std::int64_t j = j0; j <= j1; ++j) {
        const auto it = cells_.find(key(i, j));
        if (it == cells_.end()) continue;
        for (std::uint32_t index : it->second) f(index);
      }
  }

 private:
  std::pair<std::int64_t, std::int64_t> cell_of(const Eigen::Vector2d& p) const;
  static std::uint64_t key(std::int64_t i, std::int64_t j) {
    return (static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffULL);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// Unordered pairs (i < j) of points closer than range_m (distance <= range_m), sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_range_grid(
    const std::vector<Eigen::Vector2d>& points, double range_m);
// The same by checking all n(n-1)/2 pairs: the reference the grid is tested against.
std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_within_range_brute_force(
    const std::vector<Eigen::Vector2d>& points, double range_m);

}  // namespace v2vlp::sim_bridge
