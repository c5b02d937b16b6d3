#include "v2vlp/participants/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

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
  positive(options_.min_range_change_m, "min_range_change_m");
  positive(options_.max_range_change_rotation_rad, "max_range_change_rotation_rad");
  positive(options_.max_range_change_bearing_rad, "max_range_change_bearing_rad");
  positive(options_.range_change_period_s, "range_change_period_s");
  // The solver validates its own options; build one to fail here rather than on the first pair.
  (void)TwoSampleSolver(Channel::from_constants(1.0, 1.0, 0.0, 1.0), options_.solver);
}

namespace {
// The LED -> photodiode vector of a sample from both vehicles' odometry and headings (world axes,
// origin-free only as a difference between two samples of the same segments).
Eigen::Vector2d link_vector(const MatchedSample& s) {
  const Pose2 tx{s.tx_odometry, s.tx_yaw}, rx{s.rx_odometry, s.rx_yaw};
  return tx.to_world(s.emitter.mount) - rx.to_world(s.detector.mount);
}

double led_yaw(const MatchedSample& s) { return s.tx_yaw + s.emitter.boresight_rad; }
double pd_yaw(const MatchedSample& s) { return s.rx_yaw + s.detector.boresight_rad; }

// The range change's fixed point: the closed form needs eps = d2 - d1, which the odometry gives
// only with the bearing, eps = |p2| - |p2 - delta|. Exact for radial motion at the first step;
// otherwise the iterates settle within a few steps (eps is the projection of delta on the
// bearing, which moves little with the range).
// 1 nm of range change: rounding, far below the model's error.
constexpr int kRangeChangeIterations = 30;
constexpr double kRangeChangeConvergenceM = 1e-9;
// The secant step on the fixed point may go at most this many times as far as the plain step:
// a contraction f' up to 0.9 (the plain iteration's rate here is ~0.2, so 1 / (1 - f') ~ 1.25).
constexpr double kSecantMaxStretch = 10.0;
// A fixed point past the largest range change the readings allow lies on that edge, located to
// 1 um: by one solve just inside TwoSampleSolver::max_range_change when that edge is the cause,
// else by bisection. Near the edge the position moves with the square root of the range change's
// distance to it, so a micrometre leaves about a millimetre, against the closed form's model error
// of centimetres to metres in traffic (RangeChangePairsInStraightFollowing...). At most 40
// halvings of |delta| (a few metres).
constexpr double kRangeChangeEdgeM = 1e-6;
constexpr int kRangeChangeBisections = 40;
// 0.97^30 = 0.4: first guesses down to |delta| cos(66 deg), far beyond max_range_change_bearing_rad
// between the two samples' bearings at any range where 0.5 m of motion is informative.
constexpr int kRangeChangeShrinks = 30;
constexpr double kRangeChangeShrink = 0.97;
// Two candidates closer than this are one (the iteration from both mirrors can meet).
constexpr double kSameCandidateM = 1e-6;
}  // namespace

std::optional<RelativePoseEstimate> TwoSampleEstimator::range_change_pose(const PastSample& now, Link& link,
                                                                          bool& paired) {
  const MatchedSample& s2 = now.sample;
  paired = false;
  if (!options_.range_change || s2.tx_segment == 0 || s2.rx_segment == 0) return std::nullopt;
  if (s2.time_s - link.last_range_change_s < options_.range_change_period_s) return std::nullopt;
  const PastSample* partner = nullptr;
  Eigen::Vector2d delta = Eigen::Vector2d::Zero();  // v2 - v1
  for (const auto& past : link.history) {
    const MatchedSample& s1 = past.sample;
    if (s1.tx_segment != s2.tx_segment || s1.rx_segment != s2.rx_segment) continue;
    const double rotation = std::max(std::abs(angle_diff(past.led_yaw, now.led_yaw)),
                                     std::abs(angle_diff(past.pd_yaw, now.pd_yaw)));
    if (rotation > options_.max_range_change_rotation_rad) continue;
    const Eigen::Vector2d d = now.link_vector - past.link_vector;
    if (d.norm() < options_.min_range_change_m || d.norm() <= delta.norm()) continue;
    partner = &past;
    delta = d;
  }
  if (!partner) return std::nullopt;
  paired = true;  // from here every outcome is counted here
  link.last_range_change_s = s2.time_s;

  TwoSampleMeasurement m;
  m.led_yaw1 = partner->led_yaw;
  m.pd_yaw1 = partner->pd_yaw;
  m.rss1_w = partner->sample.rss_w;
  m.led_yaw2 = now.led_yaw;
  m.pd_yaw2 = now.pd_yaw;
  m.rss2_w = s2.rss_w;
  // First as if the motion were radial (receding when the light grew fainter): |eps| = |delta|.
  // A motion at an angle beta to the bearing changes the range by only |delta| cos(beta), and a
  // range change too large for the readings has no solution: then smaller ones are tried.
  const TwoSampleSolver solver(Channel(s2.emitter.emitter, s2.detector.detector), options_.solver);
  // The largest range change the readings allow (solve_range_change has no solution beyond it).
  // Sample 2's geometry, shared by every solve of this pair (only eps changes).
  const TwoSampleSolver::RangeChangeGeometry geometry = solver.range_change_geometry(m);
  const std::optional<double> edge = solver.max_range_change(m, geometry);
  double eps = s2.rss_w < partner->sample.rss_w ? delta.norm() : -delta.norm();
  // A radial motion past the edge is impossible: the shrinks that cannot have a solution are
  // skipped without solving (the same first guess as trying each).
  int shrinks = 0;
  if (edge && eps * *edge > 0.0)
    for (; shrinks < kRangeChangeShrinks && std::abs(eps) > std::abs(*edge); ++shrinks) eps *= kRangeChangeShrink;
  TwoSampleSolution first;
  first.status = SolveStatus::no_solution;  // every shrink past the edge
  for (int i = shrinks; i < kRangeChangeShrinks; ++i, eps *= kRangeChangeShrink) {
    m.range_change_m = eps;
    first = solver.solve_range_change(m, geometry);
    if (first.status != SolveStatus::no_solution) break;
  }
  if (first.status != SolveStatus::ok) {
    ++(first.status == SolveStatus::degenerate ? stats_.degenerate
       : first.status == SolveStatus::invalid  ? stats_.invalid
                                                : stats_.no_solution);
    return std::nullopt;
  }
  // The full model's mismatch of a candidate (log RSS, both samples, at its own two bearings):
  // zero for the truth without noise; the mirror of a radial motion has its bearing change.
  auto mismatch = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d p1 = p - delta;
    const auto r1 = solver.channel().received_power(p1.norm(), link_angles(std::atan2(p1.y(), p1.x()), m.led_yaw1, m.pd_yaw1));
    const auto r2 = solver.channel().received_power(p.norm(), link_angles(std::atan2(p.y(), p.x()), m.led_yaw2, m.pd_yaw2));
    if (!r1 || !r2 || !(*r1 > 0.0) || !(*r2 > 0.0)) return std::numeric_limits<double>::infinity();
    return std::abs(std::log(*r1 / m.rss1_w)) + std::abs(std::log(*r2 / m.rss2_w));
  };
  std::vector<std::pair<double, Eigen::Vector2d>> kept;  // (mismatch, position), best first
  bool any_unconverged = false;
  const auto nearest = [](const TwoSampleSolution& sol, const Eigen::Vector2d& p) {
    const Eigen::Vector2d* best = nullptr;
    for (const auto& q : sol.candidates)
      if (!best || (q.position - p).norm() < (*best - p).norm()) best = &q.position;
    return *best;
  };
  for (const TwoSampleCandidate& c : first.candidates) {
    Eigen::Vector2d p = c.position;
    double eps_ok = eps;
    double eps_before = std::numeric_limits<double>::quiet_NaN(), g_before = eps_before;  // the iterate before
    bool converged = false;
    for (int i = 0; i < kRangeChangeIterations && !converged; ++i) {
      const double next = p.norm() - (p - delta).norm();
      const double g = next - eps_ok;  // the fixed point's residual g(eps) = f(eps) - eps
      if (std::abs(g) <= kRangeChangeConvergenceM) {
        converged = true;
        break;
      }
      // The plain step next = f(eps) contracts linearly (by f', ~0.2 here); the secant on g
      // through the last two iterates superlinearly. It is taken when it goes the plain step's
      // way by at most kSecantMaxStretch times as far; past the readings' edge, the plain step.
      double trial = next;
      if (std::isfinite(g_before) && g != g_before) {
        const double secant = eps_ok - g * (eps_ok - eps_before) / (g - g_before);
        if ((secant - eps_ok) * g > 0.0 && std::abs(secant - eps_ok) <= kSecantMaxStretch * std::abs(g)) trial = secant;
      }
      m.range_change_m = trial;
      TwoSampleSolution sol = solver.solve_range_change(m, geometry);
      if (sol.status == SolveStatus::no_solution && trial != next) {
        m.range_change_m = trial = next;
        sol = solver.solve_range_change(m, geometry);
      }
      if (sol.status == SolveStatus::ok) {
        p = nearest(sol, p);
        eps_before = eps_ok;
        g_before = g;
        eps_ok = trial;
        continue;
      }
      if (sol.status != SolveStatus::no_solution) break;
      // Past the largest range change the readings allow (the mirror pair merged on the axis of
      // the gain): the fixed point lies on that edge. When the readings' edge lies between, one
      // solve just inside it finds it (beyond it there is no solution, by construction); else,
      // or when another filter refuses that solve, bisect to where the solutions end.
      double eps_fail = next;
      if (edge && (*edge - eps_ok) * (eps_fail - *edge) > 0.0) {
        const double toward_fail = eps_fail > eps_ok ? 1.0 : -1.0;
        const double inside = *edge - toward_fail * 0.25 * kRangeChangeEdgeM;
        if ((inside - eps_ok) * toward_fail > 0.0) {
          m.range_change_m = inside;
          const TwoSampleSolution at_edge = solver.solve_range_change(m, geometry);
          if (at_edge.status == SolveStatus::ok) {
            p = nearest(at_edge, p);
            eps_ok = inside;
            eps_fail = *edge + toward_fail * 0.25 * kRangeChangeEdgeM;
          } else {
            eps_fail = inside;
          }
        }
      }
      for (int b = 0; b < kRangeChangeBisections && std::abs(eps_fail - eps_ok) > kRangeChangeEdgeM; ++b) {
        m.range_change_m = 0.5 * (eps_ok + eps_fail);
        const TwoSampleSolution mid = solver.solve_range_change(m, geometry);
        if (mid.status == SolveStatus::ok) {
          p = nearest(mid, p);
          eps_ok = *m.range_change_m;
        } else {
          eps_fail = *m.range_change_m;
        }
      }
      converged = std::abs(eps_fail - eps_ok) <= kRangeChangeEdgeM;
    }
    if (!converged) {
      any_unconverged = true;
      continue;
    }
    // The closed form's model: the vector kept its direction (and the boresights theirs).
    const Eigen::Vector2d p1 = p - delta;
    if (std::abs(std::atan2(p1.x() * p.y() - p1.y() * p.x(), p1.dot(p))) > options_.max_range_change_bearing_rad)
      continue;
    bool seen = false;
    for (const auto& k : kept) seen = seen || (k.second - p).norm() < kSameCandidateM;
    const double miss = mismatch(p);
    if (!seen && std::isfinite(miss)) kept.emplace_back(miss, p);
  }
  if (kept.empty()) {
    ++(any_unconverged ? stats_.not_converged : stats_.no_solution);
    return std::nullopt;
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  RelativePoseEstimate e = centre_to_centre(kept.front().second, s2.emitter, s2.tx_yaw, s2.detector, s2.rx_yaw);
  e.time_s = s2.time_s;
  e.ego_station_id = s2.rx_station_id;
  e.neighbour_station_id = s2.tx_station_id;
  e.method = to_string(TwoSampleMethod::range_change);
  e.candidates = static_cast<int>(kept.size());
  e.status = kept.size() == 1 ? "ok" : "ambiguous";
  return e;
}

void TwoSampleEstimator::forget(std::uint32_t neighbour) {
  for (auto it = links_.begin(); it != links_.end();)
    it = std::get<1>(it->first) == neighbour ? links_.erase(it) : std::next(it);
}

std::vector<RelativePoseEstimate> TwoSampleEstimator::add(const MatchedSample& s2) {
  ++stats_.samples;
  std::vector<RelativePoseEstimate> out;
  Link& link = links_[std::make_tuple(s2.detector_id, s2.tx_station_id, s2.led_id)];
  auto& history = link.history;
  while (!history.empty() && history.front().sample.time_s < s2.time_s - options_.max_pair_dt_s) history.pop_front();
  const std::uint64_t first_kept = history.empty() ? link.next_sequence : history.front().sequence;
  link.led_yaws.expire_before(first_kept);
  link.pd_yaws.expire_before(first_kept);

  // The new sample as it will be kept: both passes over the history compare against it.
  PastSample now{s2, link_vector(s2), led_yaw(s2), pd_yaw(s2)};
  now.sample.tx_beacons.clear();  // the window's (the history keeps a copy of every sample)
  now.sample.rx_beacons.clear();
  now.sequence = link.next_sequence++;
  now.led_unwrapped = history.empty() ? now.led_yaw : history.back().led_unwrapped + angle_diff(history.back().led_yaw, now.led_yaw);
  now.pd_unwrapped = history.empty() ? now.pd_yaw : history.back().pd_unwrapped + angle_diff(history.back().pd_yaw, now.pd_yaw);
  // |angle_diff(past, now)| is at most the unwrapped difference, so below the threshold (less a
  // margin for the unwrapped sums' rounding, ~1e-16 rad a sample) no past sample can pair. A
  // non-finite yaw (the caller's matcher refuses them) makes the bound NaN: the history is scanned.
  constexpr double kUnwrapRoundingRad = 1e-9;
  const double turned_at_most = std::max(link.led_yaws.farthest_from(now.led_unwrapped),
                                         link.pd_yaws.farthest_from(now.pd_unwrapped));
  const bool may_have_rotated = !(turned_at_most < options_.min_rotation_rad - kUnwrapRoundingRad);
  const PastSample* best = nullptr;
  double best_rotation = 0.0;
  bool any_moved = false;
  if (may_have_rotated && s2.tx_segment != 0 && s2.rx_segment != 0) {
    for (const auto& past : history) {
      const MatchedSample& s1 = past.sample;
      if (s1.tx_segment != s2.tx_segment || s1.rx_segment != s2.rx_segment) continue;
      const double rotation = std::max(std::abs(angle_diff(past.led_yaw, now.led_yaw)),
                                       std::abs(angle_diff(past.pd_yaw, now.pd_yaw)));
      if (rotation < options_.min_rotation_rad || rotation <= best_rotation) continue;
      if ((past.link_vector - now.link_vector).norm() > options_.max_relative_motion_m) {
        any_moved = true;
        continue;
      }
      best = &past;
      best_rotation = rotation;
    }
  }
  if (!best) {
    bool paired = false;
    if (auto e = range_change_pose(now, link, paired)) {
      ++stats_.solved;
      out.push_back(std::move(*e));
    } else if (!paired) {
      ++(any_moved ? stats_.moved : stats_.unpaired);
    }
  } else {
    TwoSampleMeasurement m;
    m.led_yaw1 = best->led_yaw;
    m.pd_yaw1 = best->pd_yaw;
    m.rss1_w = best->sample.rss_w;
    m.led_yaw2 = now.led_yaw;
    m.pd_yaw2 = now.pd_yaw;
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
  history.push_back(now);
  link.led_yaws.push(now.sequence, now.led_unwrapped);
  link.pd_yaws.push(now.sequence, now.pd_unwrapped);
  return out;
}

void TwoSampleEstimator::SlidingRange::push(std::uint64_t sequence, double value) {
  while (!max_.empty() && max_.back().second <= value) max_.pop_back();
  max_.emplace_back(sequence, value);
  while (!min_.empty() && min_.back().second >= value) min_.pop_back();
  min_.emplace_back(sequence, value);
}

void TwoSampleEstimator::SlidingRange::expire_before(std::uint64_t first_kept) {
  while (!max_.empty() && max_.front().first < first_kept) max_.pop_front();
  while (!min_.empty() && min_.front().first < first_kept) min_.pop_front();
}

double TwoSampleEstimator::SlidingRange::farthest_from(double v) const {
  if (max_.empty()) return 0.0;
  return std::max(max_.front().second - v, v - min_.front().second);
}

}  // namespace v2vlp::participants
