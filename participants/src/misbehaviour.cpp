#include "v2vlp/participants/misbehaviour.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::participants {

namespace {

// Data times are sums of periods: a span meets its bound when at most this much short of it.
constexpr double kTimeSlack = 1e-6;
// The wire's "length unavailable" (msg::VEHICLE_LENGTH_UNAVAILABLE_M, CAM's code).
constexpr double kLengthUnavailableM = 102.3;

const MisbehaviourOptions& validated(const MisbehaviourOptions& o) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("MisbehaviourOptions.") + field + " must be finite and > 0");
  };
  auto non_negative = [](double v, const char* field) {
    if (!(std::isfinite(v) && v >= 0.0))
      throw std::invalid_argument(std::string("MisbehaviourOptions.") + field + " must be finite and >= 0");
  };
  positive(o.max_yaw_rate_rad_s, "max_yaw_rate_rad_s");
  positive(o.max_speed_mps, "max_speed_mps");
  non_negative(o.max_tyre_slip_rad, "max_tyre_slip_rad");
  positive(o.unknown_length_m, "unknown_length_m");
  non_negative(o.min_direction_displacement_m, "min_direction_displacement_m");
  non_negative(o.max_direction_gap_s, "max_direction_gap_s");
  non_negative(o.compass_white_sigma_rad, "compass_white_sigma_rad");
  non_negative(o.kinematic_sigmas, "kinematic_sigmas");
  positive(o.max_chi2_per_dof, "max_chi2_per_dof");
  positive(o.max_position_sigma_m, "max_position_sigma_m");
  positive(o.max_heading_sigmas, "max_heading_sigmas");
  positive(o.min_light_to_prior_information, "min_light_to_prior_information");
  non_negative(o.persistence_s, "persistence_s");
  non_negative(o.exclusion_s, "exclusion_s");
  non_negative(o.probation_s, "probation_s");
  positive(o.history_s, "history_s");
  return o;
}

}  // namespace

MisbehaviourDetector::MisbehaviourDetector(std::uint32_t ego_station_id, MisbehaviourOptions options)
    : ego_(ego_station_id), options_(validated(options)) {}

void MisbehaviourDetector::exclude(Station& st, double from, double at, double probation) {
  if (at > st.excluded_until_s) {  // not excluded at this time: a new exclusion
    ++stats_.flagged;
    st.excluded_from_s = from;
  } else {
    st.excluded_from_s = std::min(st.excluded_from_s, from);
  }
  st.excluded_until_s = std::max(st.excluded_until_s, at + options_.exclusion_s);
  // The evidence builds afresh after the exclusion, and the neighbour must show one consistent
  // fit before its poses are published again.
  st.window.reset();
  st.snapshot.reset();
  st.probation_needs_s = st.probation ? std::max(st.probation_needs_s, probation) : probation;
  st.probation = true;
  st.consistent_since.reset();
}

void MisbehaviourDetector::forget_old(double newest) {
  for (auto it = stations_.begin(); it != stations_.end();) {
    const Station& st = it->second;
    if (st.last_heard_s < newest - options_.history_s && st.excluded_until_s < newest - options_.history_s)
      it = stations_.erase(it);
    else
      ++it;
  }
}

void MisbehaviourDetector::add_beacon(const BeaconData& b) {
  if (!options_.enabled || b.station_id == ego_) return;
  if (!(std::isfinite(b.time_s) && std::isfinite(b.heading_deg))) return;  // the matcher rejects these
  if (b.time_s > newest_s_) {
    newest_s_ = b.time_s;
    forget_old(newest_s_);
  }
  Station& st = stations_[b.station_id];
  st.last_heard_s = std::max(st.last_heard_s, b.time_s);
  check_kinematics(st, b);
}

void MisbehaviourDetector::check_kinematics(Station& st, const BeaconData& b) {
  const double yaw = heading_deg_to_yaw(b.heading_deg);
  const LastBeacon now{b.time_s, yaw, b.odometer_m, b.odometer_available() ? b.odometer_variance_m2 : -1.0,
                       b.odometer_epoch};
  if (!st.last || !(b.time_s > st.last->time_s)) {
    st.last = now;
    return;
  }
  const LastBeacon p = *st.last;
  st.last = now;
  const double dt = b.time_s - p.time_s;
  const double k = options_.kinematic_sigmas;
  const double white = options_.compass_white_sigma_rad;
  bool violated = false;

  // Heading: the turn between two readings, each with the compass' white noise.
  const double dyaw = angle_diff(p.yaw, yaw);  // 359 deg -> 1 deg is a 2 deg turn
  if (std::abs(dyaw) > options_.max_yaw_rate_rad_s * dt + k * std::sqrt(2.0) * white) {
    ++stats_.heading_jumps;
    violated = true;
  }

  // Displacement since the previous beacon, as the frame matcher takes it: the odometers'
  // difference (world axes) when both have one of the same epoch, else the beacon's own
  // displacement (body frame of the previous beacon sent).
  Eigen::Vector2d d;
  double variance = 0.0;  // per axis
  bool world = false, have = false;
  if (b.odometer_available() && p.odometer_variance >= 0.0 && p.odometer_epoch == b.odometer_epoch) {
    d = b.odometer_m - p.odometer;
    variance = std::max(0.0, b.odometer_variance_m2 - p.odometer_variance);
    world = have = true;
  } else if (b.displacement_available()) {
    d = b.displacement_m;
    variance = b.displacement_std_m * b.displacement_std_m;
    have = true;
  }
  if (have && d.allFinite() && std::isfinite(variance)) {
    const double dist = d.norm(), sd = std::sqrt(variance);
    if (dist > options_.max_speed_mps * dt + k * std::sqrt(2.0) * sd) {
      ++stats_.speed_jumps;
      violated = true;
    } else if (dt <= options_.max_direction_gap_s && dist >= std::max(options_.min_direction_displacement_m, k * sd)) {
      // The chord of a steady turn points half-way between the two headings; forwards or
      // backwards (the deviation folded into [0, 90 deg]).
      const double expected = world ? p.yaw + 0.5 * dyaw : 0.5 * dyaw;
      double dev = std::abs(wrap_pi(std::atan2(d.y(), d.x()) - expected));
      if (dev > 0.5 * kPi) dev = kPi - dev;
      // The slip of a point up to the vehicle's length ahead of the rear axle, on a turn of
      // radius dist / |dyaw|; the tyres' slip; and half the turn: an unsteady turn, or a lost
      // beacon the displacement is relative to, moves the chord off the mean heading by up to that.
      const double length = b.length_m > 0.0 && b.length_m < kLengthUnavailableM
                                ? std::min(b.length_m, options_.unknown_length_m)
                                : options_.unknown_length_m;
      const double slip = std::atan(length * std::abs(dyaw) / dist) + options_.max_tyre_slip_rad;
      const double noise = std::sqrt(0.5 * white * white + (sd / dist) * (sd / dist));
      if (dev > slip + 0.5 * std::abs(dyaw) + k * noise) {
        ++stats_.sideways;
        violated = true;
      }
    }
  }
  if (violated) exclude(st, p.time_s, b.time_s, 0.0);
}

void MisbehaviourDetector::add_fit(const WindowFitReport& f) {
  if (!options_.enabled || f.neighbour_station_id == ego_) return;
  fits_seen_ = true;
  Station& st = stations_[f.neighbour_station_id];
  st.last_heard_s = std::max(st.last_heard_s, f.time_s);
  const WindowEstimator::Result& r = f.result;
  if (r.status != WindowEstimator::Status::ok && r.status != WindowEstimator::Status::ambiguous) return;

  bool judged = false, inconsistent = false;
  // The LED claims: the readings of a fit that locates the neighbour test them.
  const double sigma = worst_position_sigma(r.covariance);
  if (r.degrees_of_freedom > 0 && sigma <= options_.max_position_sigma_m && std::isfinite(r.chi2)) {
    judged = true;
    if (r.chi2 > options_.max_chi2_per_dof * r.degrees_of_freedom) {
      ++stats_.misfits;
      inconsistent = true;
    }
  }
  // The heading claim: the fit combined the light's heading with the prior (mean, information
  // i_prior); undone, the light's own is psi + (psi - mean) i_prior / i_light, with variance
  // 1 / i_light, to be compared with the compasses' claim before any learned bias.
  const double prior_sigma = r.heading_prior_sigma;
  const double i_prior = std::isfinite(prior_sigma) && prior_sigma > 0.0 ? 1.0 / (prior_sigma * prior_sigma) : 0.0;
  const double i_light = r.heading_information_from_light;
  if (i_prior > 0.0 && std::isfinite(i_light) && i_light >= options_.min_light_to_prior_information * i_prior &&
      std::isfinite(f.compass_heading) && std::isfinite(f.compass_heading_sigma) && f.compass_heading_sigma > 0.0 &&
      std::isfinite(r.state.heading)) {
    judged = true;
    const double pull = angle_diff(f.problem.heading_prior_mean, r.state.heading);
    const double psi_light = r.state.heading + pull * i_prior / i_light;
    const double sd = std::sqrt(1.0 / i_light + f.compass_heading_sigma * f.compass_heading_sigma);
    if (std::abs(angle_diff(f.compass_heading, psi_light)) > options_.max_heading_sigmas * sd) {
      ++stats_.heading_disagreements;
      inconsistent = true;
    }
  }
  if (!judged) return;
  ++stats_.fits_checked;
  std::optional<Streak>& streak = std::strcmp(f.method, "snapshot") == 0 ? st.snapshot : st.window;
  if (!inconsistent) {
    streak.reset();
    if (st.probation && f.time_s > st.excluded_until_s) {
      if (!st.consistent_since) st.consistent_since = f.time_s;
      if (f.time_s - *st.consistent_since >= st.probation_needs_s - kTimeSlack) {
        st.probation = false;
        st.consistent_since.reset();
      }
    }
    return;
  }
  st.consistent_since.reset();
  if (!streak) streak = Streak{f.time_s, f.time_s};
  streak->last_s = std::max(streak->last_s, f.time_s);
  if (streak->last_s - streak->first_s >= options_.persistence_s - kTimeSlack)
    exclude(st, streak->first_s, f.time_s, options_.probation_s);
}

bool MisbehaviourDetector::excluded(std::uint32_t station, double t) const {
  const auto it = stations_.find(station);
  return it != stations_.end() && t >= it->second.excluded_from_s && t <= it->second.excluded_until_s;
}

bool MisbehaviourDetector::suspect(std::uint32_t station) const {
  const auto it = stations_.find(station);
  if (it == stations_.end()) return false;
  const Station& st = it->second;
  // Probation needs fits to end it: without a window estimator there are none.
  return st.window || st.snapshot || (st.probation && fits_seen_);
}

bool MisbehaviourDetector::admit(const MatchedSample& s) {
  if (!options_.enabled || !excluded(s.tx_station_id, s.time_s)) return true;
  ++stats_.samples_withheld;
  return false;
}

std::vector<RelativePoseEstimate> MisbehaviourDetector::filter(std::vector<RelativePoseEstimate> poses) {
  if (!options_.enabled) return poses;
  const auto withheld = [&](const RelativePoseEstimate& p) {
    return excluded(p.neighbour_station_id, p.time_s) || suspect(p.neighbour_station_id);
  };
  const auto end = std::remove_if(poses.begin(), poses.end(), withheld);
  stats_.poses_withheld += static_cast<std::uint64_t>(poses.end() - end);
  poses.erase(end, poses.end());
  return poses;
}

}  // namespace v2vlp::participants
