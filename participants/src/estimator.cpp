#include "v2vlp/participants/estimator.hpp"

#include <cmath>
#include <iterator>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::participants {

RelativePoseEstimate centre_to_centre(const Eigen::Vector2d& led_minus_pd_world, const MountedEmitter& emitter,
                                      double tx_yaw, const MountedDetector& detector, double rx_yaw) {
  // LED = tx_centre + R(tx_yaw) led_mount, PD = rx_centre + R(rx_yaw) pd_mount, hence
  // tx_centre - rx_centre = (LED - PD) + R(rx_yaw) pd_mount - R(tx_yaw) led_mount.
  const Pose2 rx{Eigen::Vector2d::Zero(), rx_yaw};
  const Pose2 tx{Eigen::Vector2d::Zero(), tx_yaw};
  const Eigen::Vector2d centre_world = led_minus_pd_world + rx.to_world(detector.mount) - tx.to_world(emitter.mount);
  RelativePoseEstimate e;
  e.position_body = rx.to_body(centre_world);
  e.relative_yaw = angle_diff(rx_yaw, tx_yaw);
  return e;
}

EstimatorStats& EstimatorStats::operator+=(const EstimatorStats& o) {
  samples += o.samples;
  unpaired += o.unpaired;
  moved += o.moved;
  solved += o.solved;
  degenerate += o.degenerate;
  no_solution += o.no_solution;
  invalid += o.invalid;
  updates += o.updates;
  fits += o.fits;
  ambiguous += o.ambiguous;
  not_converged += o.not_converged;
  no_observations += o.no_observations;
  too_few_readings += o.too_few_readings;
  poor_fit += o.poor_fit;
  uncertain += o.uncertain;
  stale += o.stale;
  return *this;
}

TwoSampleEstimator::TwoSampleEstimator(TwoSampleEstimatorOptions options) : options_(options) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("TwoSampleEstimatorOptions.") + field + " must be finite and > 0");
  };
  positive(options_.max_pair_dt_s, "max_pair_dt_s");
  positive(options_.max_relative_motion_m, "max_relative_motion_m");
  positive(options_.min_rotation_rad, "min_rotation_rad");
  // The solver validates its own options; build one to fail here rather than on the first pair.
  (void)TwoSampleSolver(Channel::from_constants(1.0, 1.0, 0.0, 1.0), options_.solver);
}

void TwoSampleEstimator::forget(std::uint32_t neighbour) {
  for (auto it = links_.begin(); it != links_.end();)
    it = std::get<1>(it->first) == neighbour ? links_.erase(it) : std::next(it);
}

std::vector<RelativePoseEstimate> TwoSampleEstimator::add(const MatchedSample& s2) {
  ++stats_.samples;
  std::vector<RelativePoseEstimate> out;
  auto& history = links_[std::make_tuple(s2.detector_id, s2.tx_station_id, s2.led_id)];
  while (!history.empty() && history.front().time_s < s2.time_s - options_.max_pair_dt_s) history.pop_front();

  const double led_yaw2 = s2.tx_yaw + s2.emitter.boresight_rad;
  const double pd_yaw2 = s2.rx_yaw + s2.detector.boresight_rad;
  auto link_vector = [](const MatchedSample& s) {
    const Pose2 tx{s.tx_odometry, s.tx_yaw}, rx{s.rx_odometry, s.rx_yaw};
    return Eigen::Vector2d(tx.to_world(s.emitter.mount) - rx.to_world(s.detector.mount));
  };
  const MatchedSample* best = nullptr;
  double best_rotation = 0.0;
  bool any_moved = false;
  if (s2.tx_segment != 0 && s2.rx_segment != 0) {
    const Eigen::Vector2d v2 = link_vector(s2);
    for (const auto& s1 : history) {
      if (s1.tx_segment != s2.tx_segment || s1.rx_segment != s2.rx_segment) continue;
      const double rotation = std::max(std::abs(angle_diff(s1.tx_yaw + s1.emitter.boresight_rad, led_yaw2)),
                                       std::abs(angle_diff(s1.rx_yaw + s1.detector.boresight_rad, pd_yaw2)));
      if (rotation < options_.min_rotation_rad || rotation <= best_rotation) continue;
      if ((link_vector(s1) - v2).norm() > options_.max_relative_motion_m) {
        any_moved = true;
        continue;
      }
      best = &s1;
      best_rotation = rotation;
    }
  }
  if (!best) {
    ++(any_moved ? stats_.moved : stats_.unpaired);
  } else {
    const MatchedSample& s1 = *best;
    TwoSampleMeasurement m;
    m.led_yaw1 = s1.tx_yaw + s1.emitter.boresight_rad;
    m.pd_yaw1 = s1.rx_yaw + s1.detector.boresight_rad;
    m.rss1_w = s1.rss_w;
    m.led_yaw2 = led_yaw2;
    m.pd_yaw2 = pd_yaw2;
    m.rss2_w = s2.rss_w;
    // The channel of sample 2's parameters: the neighbour's latest beacon describes its LED.
    const TwoSampleSolver solver(Channel(s2.emitter.emitter, s2.detector.detector), options_.solver);
    const TwoSampleSolution sol = solver.solve(m);
    switch (sol.status) {
      case SolveStatus::ok: {
        ++stats_.solved;
        RelativePoseEstimate e =
            centre_to_centre(sol.candidates.front().position, s2.emitter, s2.tx_yaw, s2.detector, s2.rx_yaw);
        e.time_s = s2.time_s;
        e.ego_station_id = s2.rx_station_id;
        e.neighbour_station_id = s2.tx_station_id;
        e.method = to_string(sol.method);
        e.candidates = static_cast<int>(sol.candidates.size());
        e.status = sol.candidates.size() == 1 ? "ok" : "ambiguous";
        out.push_back(std::move(e));
        break;
      }
      case SolveStatus::degenerate: ++stats_.degenerate; break;
      case SolveStatus::no_solution: ++stats_.no_solution; break;
      case SolveStatus::invalid: ++stats_.invalid; break;
    }
  }
  history.push_back(s2);
  return out;
}

}  // namespace v2vlp::participants
