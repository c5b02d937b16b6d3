#pragma once
// Two vehicles on known trajectories, their truth.csv, and poses.csv = truth + known offsets.
//
//  - station 1 (the ego) stands at the origin and turns clockwise at 20 deg/s:
//    heading(t) = 355 + 20 t deg (mod 360): the truth samples at 0.2 s and 0.3 s read 359 and 1 deg;
//  - station 2 drives north at 5 m/s: centre (2, 10 + 5 t) m, heading 0;
//  - station 4 stands at (-8, 5) m: about 8 m to the ego's left, outside the active zone;
//  - station 5 stands at (0, 40) m: 40 m ahead, outside the active zone.
// Truth every 0.1 s over [0, 2] s. Both motions are linear in time (position of 2, heading of
// 1), so linear interpolation of the truth is exact between samples and any difference
// between the report and the offsets put into the poses is the evaluation's fault.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/vehicle.hpp"

namespace v2vlp::evaluation::test {

inline double ego_heading_deg(double t) { return wrap_360(355.0 + 20.0 * t); }
inline Eigen::Vector2d neighbour_centre(std::uint32_t station, double t) {
  if (station == 4) return {-8.0, 5.0};
  if (station == 5) return {0.0, 40.0};
  return {2.0, 10.0 + 5.0 * t};
}

// A neighbour's true centre in the ego's body frame, from the analytic trajectories.
inline Eigen::Vector2d true_relative(double t, std::uint32_t station = 2) {
  const double yaw = heading_deg_to_yaw(ego_heading_deg(t));
  const Eigen::Vector2d d = neighbour_centre(station, t);  // the ego stands at the origin
  return {std::cos(yaw) * d.x() + std::sin(yaw) * d.y(), -std::sin(yaw) * d.x() + std::cos(yaw) * d.y()};
}

inline std::string num(double v) { return io::format_double(v); }

// The result of one method, a reference into r (a temporary RunResult would leave it dangling:
// keep the result in a variable). Throws when the run has no such method.
inline const MethodResult& method(const RunResult& r, const std::string& name) {
  for (const auto& m : r.methods)
    if (m.method == name) return m;
  throw std::runtime_error("no method " + name);
}

inline std::string truth_csv() {
  std::ostringstream s;
  s << "time_s,station_id,east_m,north_m,heading_deg\n";
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    s << num(t) << ",1,0,0," << num(ego_heading_deg(t)) << "\n";
    for (std::uint32_t station : {2u, 4u, 5u}) {
      const Eigen::Vector2d c = neighbour_centre(station, t);
      s << num(t) << "," << station << "," << num(c.x()) << "," << num(c.y()) << ",0\n";
    }
  }
  return s.str();
}

struct PlannedPose {
  double t;
  std::uint32_t ego, neighbour;
  double error;      // the offset's length [m]
  double direction;  // the offset's direction in the ego frame [rad]
  std::string method, status;
  bool has_position = true;
};

// `window`: 10 poses of station 2 between truth samples (t = 0.05 + 0.1 k) with errors
// 0.01 .. 0.10 m, the 4th ambiguous; two of station 4 (0.5 m) and one of station 5 (0.7 m),
// outside the active zone; one degenerate output without a position; one pose after the
// truth's span and one about an unknown station (both unmatched).
// `gnss_diff`: errors 1, 2, 3, 4 m at t = 0.3, 0.6, 0.9, 1.2 s.
inline std::vector<PlannedPose> planned_poses() {
  std::vector<PlannedPose> p;
  for (int k = 0; k < 10; ++k)
    p.push_back({0.05 + 0.1 * k, 1, 2, 0.01 * (k + 1), 0.7 * k, "window", k == 3 ? "ambiguous" : "ok"});
  p.push_back({0.5, 1, 4, 0.5, 2.0, "window", "ok"});
  p.push_back({1.0, 1, 4, 0.5, -1.0, "window", "ok"});
  p.push_back({0.7, 1, 5, 0.7, 0.3, "window", "ok"});
  p.push_back({1.5, 1, 2, 0.0, 0.0, "window", "degenerate", false});
  p.push_back({2.5, 1, 2, 0.5, 0.0, "window", "ok"});
  p.push_back({0.5, 1, 3, 0.5, 0.0, "window", "ok"});
  const double gnss_t[] = {0.3, 0.6, 0.9, 1.2};
  for (int k = 0; k < 4; ++k) p.push_back({gnss_t[k], 1, 2, 1.0 + k, 1.0 + 2.0 * k, "gnss_diff", "ok"});
  return p;
}

inline std::string poses_csv(const std::vector<PlannedPose>& poses) {
  std::ostringstream s;
  s << "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status\n";
  for (const auto& p : poses) {
    s << num(p.t) << "," << p.ego << "," << p.neighbour << ",";
    if (p.has_position) {
      const Eigen::Vector2d est = true_relative(p.t, p.neighbour) + p.error * Eigen::Vector2d(std::cos(p.direction), std::sin(p.direction));
      s << num(est.x()) << "," << num(est.y()) << ",0," << num(est.norm());
    } else {
      s << ",,,";
    }
    s << "," << p.method << "," << p.status << "\n";
  }
  return s.str();
}

// Link instants of pair (1, 2) every 0.1 s over [0, 1.9] s, plus one duplicate row.
inline std::string links_csv() {
  std::ostringstream s;
  s << "time_s,ego_station_id,neighbour_station_id\n";
  for (int k = 0; k < 20; ++k) s << num(0.1 * k) << ",1,2\n";
  s << num(0.5) << ",1,2\n";
  return s.str();
}

// GNSS of the gnss_diff tests: fixes every 0.05 s over [0, 2.6] s (past the truth's end at
// 2 s) = the analytic centre + an error linear in time, so that interpolating between fixes is
// exact: ego (1, t - 0.5) m, every neighbour (-2 t, 1.5) m. The neighbour's fix minus the ego's
// is then off by (-1 - 2 t, 2 - t): an error of sqrt(5 (1 + t^2)) m in any frame. The ego has
// no fix in (0.4, 0.95) s: a gap wider than the truth's max_gap_s of 0.5 s.
inline Eigen::Vector2d gnss_error(std::uint32_t station, double t) {
  return station == 1 ? Eigen::Vector2d(1.0, t - 0.5) : Eigen::Vector2d(-2.0 * t, 1.5);
}
inline std::string gnss_csv() {
  std::ostringstream s;
  s << "time_s,station_id,east_m,north_m\n";
  for (int k = 0; k <= 52; ++k) {
    const double t = 0.05 * k;
    for (std::uint32_t station : {1u, 2u, 4u}) {
      if (station == 1 && k > 8 && k < 19) continue;  // the ego's gap: no fix at 0.45 .. 0.9 s
      const Eigen::Vector2d c = (station == 1 ? Eigen::Vector2d::Zero() : neighbour_centre(station, t)) + gnss_error(station, t);
      s << num(t) << "," << station << "," << num(c.x()) << "," << num(c.y()) << "\n";
    }
  }
  return s.str();
}
// Link instants of the gnss_diff tests: pair (1, 2) every 0.01 s over [0, 1] s and once at
// 2.5 s (after the truth's end), pair (1, 4) every 0.01 s over [0, 0.3] s, one duplicate row.
inline std::string gnss_links_csv() {
  std::ostringstream s;
  s << "time_s,ego_station_id,neighbour_station_id\n";
  for (int k = 0; k <= 100; ++k) s << num(0.01 * k) << ",1,2\n";
  for (int k = 0; k <= 30; ++k) s << num(0.01 * k) << ",1,4\n";
  s << num(0.2) << ",1,4\n" << num(2.5) << ",1,2\n";
  return s.str();
}

// A scratch directory removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "v2vlp-eval-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string path(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  const std::filesystem::path& root() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace v2vlp::evaluation::test
