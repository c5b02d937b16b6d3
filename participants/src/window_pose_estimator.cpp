#include "v2vlp/participants/window_pose_estimator.hpp"

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::participants {

namespace {

// Sample times are sums of periods: compare them with a margin far below any sensor period.
constexpr double kTimeEpsilon = 1e-9;
// The update period is met when at most this much short of it (10 us): a period of 0.1 s built
// from ten 0.01 s steps may land a few ulps below 0.1.
constexpr double kPeriodSlack = 1e-5;

const WindowPoseEstimatorOptions& validated(const WindowPoseEstimatorOptions& o) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("WindowPoseEstimatorOptions.") + field + " must be finite and > 0");
  };
  positive(o.window_s, "window_s");
  positive(o.update_period_s, "update_period_s");
  positive(o.compass_white_sigma_rad, "compass_white_sigma_rad");
  positive(o.compass_period_s, "compass_period_s");
  positive(o.max_heading_residual_factor, "max_heading_residual_factor");
  positive(o.heading_bias_prior_sigma_rad, "heading_bias_prior_sigma_rad");
  positive(o.max_chi2_per_dof, "max_chi2_per_dof");
  if (!(o.bias_learning_max_chi2_sigmas > 0.0))  // infinite: every window is learnt from
    throw std::invalid_argument("WindowPoseEstimatorOptions.bias_learning_max_chi2_sigmas must be > 0");
  positive(o.max_position_sigma_m, "max_position_sigma_m");
  if (!(std::isfinite(o.covariance_chi2_allowance_sigmas) && o.covariance_chi2_allowance_sigmas >= 0.0))
    throw std::invalid_argument("WindowPoseEstimatorOptions.covariance_chi2_allowance_sigmas must be finite and >= 0");
  if (!(std::isfinite(o.warm_start_max_age_s) && o.warm_start_max_age_s >= 0.0))
    throw std::invalid_argument("WindowPoseEstimatorOptions.warm_start_max_age_s must be finite and >= 0");
  if (o.min_window_readings < 1) throw std::invalid_argument("WindowPoseEstimatorOptions.min_window_readings must be >= 1");
  // Three unknowns: fewer readings than that cannot fix a snapshot even with the compass prior.
  if (o.min_snapshot_readings < 2)
    throw std::invalid_argument("WindowPoseEstimatorOptions.min_snapshot_readings must be >= 2");
  if (o.max_instants < 2) throw std::invalid_argument("WindowPoseEstimatorOptions.max_instants must be >= 2");
  o.receiver_noise.validate();
  return o;
}

Eigen::Matrix2d rot(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

bool fits_well(const WindowEstimator::Result& r, double max_chi2_per_dof) {
  return r.degrees_of_freedom <= 0 || r.chi2 <= max_chi2_per_dof * r.degrees_of_freedom;
}

// The chi-square within max_sigmas standard deviations of its expectation (chi2 ~ dof +- sqrt(2 dof)).
bool explains_readings(const WindowEstimator::Result& r, double max_sigmas) {
  const double dof = r.degrees_of_freedom;
  return dof > 0.0 && r.chi2 <= dof + max_sigmas * std::sqrt(2.0 * dof);
}

bool usable(const WindowEstimator::Result& r) {
  return r.status == WindowEstimator::Status::ok || r.status == WindowEstimator::Status::ambiguous;
}

}  // namespace

double worst_position_sigma(const Eigen::Matrix3d& c) {
  const Eigen::Matrix2d p = c.topLeftCorner<2, 2>();
  if (!p.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const double var = 0.5 * p.trace() + std::sqrt(0.25 * std::pow(p(0, 0) - p(1, 1), 2) + p(0, 1) * p(0, 1));
  return std::sqrt(std::max(0.0, var));
}

// The relative state at instant `from` moved to instant `to` by both vehicles' compasses and
// odometry (world axes): a start for the next fit, which corrects what the sensors got wrong.
RelativeState WindowPoseEstimator::carry_between_instants(const RelativeState& s, const Instant& from, const Instant& to) {
  const Eigen::Vector2d world = rot(from.rx_yaw) * s.position + (to.tx_odometry - from.tx_odometry) -
                                (to.rx_odometry - from.rx_odometry);
  RelativeState carried;
  carried.position = rot(-to.rx_yaw) * world;
  carried.heading = wrap_pi(s.heading + angle_diff(from.tx_yaw, to.tx_yaw) - angle_diff(from.rx_yaw, to.rx_yaw));
  return carried;
}

WindowPoseEstimator::WindowPoseEstimator(const VehicleConfig& ego, WindowPoseEstimatorOptions options)
    : ego_(ego), options_(validated(options)), solver_(ego, options_.receiver_noise, options_.solver) {}

std::vector<std::uint32_t> WindowPoseEstimator::neighbours() const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, n] : neighbours_) ids.push_back(id);
  return ids;
}

std::optional<double> WindowPoseEstimator::heading_bias_rad(std::uint32_t neighbour) const {
  const auto it = neighbours_.find(neighbour);
  if (it == neighbours_.end()) return std::nullopt;
  return it->second.bias.bias_rad();
}

void WindowPoseEstimator::forget_old_neighbours(double newest) {
  // A neighbour not heard for a whole window has nothing left to fit: its state goes (bounded
  // memory; a neighbour that comes back starts afresh).
  for (auto it = neighbours_.begin(); it != neighbours_.end();) {
    if (it->second.instants.empty() || it->second.instants.back().time_s < newest - options_.window_s - kTimeEpsilon)
      it = neighbours_.erase(it);
    else
      ++it;
  }
}

void WindowPoseEstimator::forget(std::uint32_t neighbour) {
  neighbours_.erase(neighbour);
  // The newest time is the remaining neighbours' (a restarted clock's samples are older).
  newest_time_s_ = -1e300;
  for (const auto& [id, n] : neighbours_)
    if (!n.instants.empty()) newest_time_s_ = std::max(newest_time_s_, n.instants.back().time_s);
}

void WindowPoseEstimator::reset() {
  neighbours_.clear();
  newest_time_s_ = -1e300;
}

std::vector<RelativePoseEstimate> WindowPoseEstimator::add(const MatchedSample& s) {
  ++stats_.samples;
  std::vector<RelativePoseEstimate> out;
  if (!(std::isfinite(s.time_s) && std::isfinite(s.rss_w) && std::isfinite(s.rx_yaw) && std::isfinite(s.tx_yaw) &&
        s.rx_odometry.allFinite() && s.tx_odometry.allFinite() && s.rx_odometry_variance >= 0.0 &&
        s.tx_odometry_variance >= 0.0 && std::isfinite(s.rx_odometry_variance + s.tx_odometry_variance))) {
    ++stats_.invalid;
    return out;
  }
  if (s.time_s > newest_time_s_) {
    newest_time_s_ = s.time_s;
    forget_old_neighbours(newest_time_s_);
  }
  auto it = neighbours_.find(s.tx_station_id);
  if (it == neighbours_.end())
    it = neighbours_
             .emplace(s.tx_station_id,
                      Neighbour(RelativeHeadingBias(options_.heading_bias_prior_sigma_rad, options_.window_s)))
             .first;
  Neighbour& n = it->second;
  if (!n.instants.empty() && s.time_s < n.instants.back().time_s - kTimeEpsilon) {
    ++stats_.stale;  // that instant was complete and has been estimated already
    return out;
  }
  n.ego_station_id = s.rx_station_id;
  n.config.station_id = s.tx_station_id;
  // The neighbour's latest beacon describes its LED: keep the newest description of each.
  auto e = std::find_if(n.config.emitters.begin(), n.config.emitters.end(),
                        [&](const MountedEmitter& m) { return m.led_id == s.led_id; });
  if (e == n.config.emitters.end()) n.config.emitters.push_back(s.emitter);
  else *e = s.emitter;

  if (n.instants.empty() || s.time_s > n.instants.back().time_s + kTimeEpsilon) {
    // The previous instant is complete: estimate at it, then open the new one.
    if (!n.instants.empty()) update(s.tx_station_id, n, out);
    Instant next{s.time_s, s.rx_yaw, s.tx_yaw, s.rx_odometry, s.tx_odometry, s.rx_segment,
                 s.tx_segment, s.rx_odometry_variance, s.tx_odometry_variance, {}};
    if (!n.instants.empty()) append_bridged(n, s, std::move(next));
    else n.instants.push_back(std::move(next));
    while (n.instants.front().time_s < s.time_s - options_.window_s - kTimeEpsilon ||
           n.instants.size() > static_cast<std::size_t>(options_.max_instants))
      n.instants.pop_front();
  }
  n.instants.back().readings.push_back({n.instants.back().time_s, s.detector_id, s.led_id, s.rss_w});
  return out;
}

namespace {
// One vehicle's side of an instant, for the bridging below.
struct Side {
  double time_s, yaw;
  Eigen::Vector2d odometry;
  double variance;
};
}  // namespace

void WindowPoseEstimator::append_bridged(Neighbour& n, const MatchedSample& s, Instant next) {
  // The odometry is in world axes, each beacon interval's share turned by the compass reading of
  // the beacon that starts it. A step is turned back into the body frame of that beacon when it
  // lies inside one interval (with the yaw interpolated at the step's start it would keep a share
  // of two readings' white noise, which no model carries). A step across beacons (a gap in the
  // light, or beacons between the samples' times) is split at them: bridge instants without
  // readings at each vehicle's beacons in between (MatchedSample::tx_beacons), every part then
  // inside one interval of either vehicle. Without the beacons (the previous instant is not the
  // matcher's previous sample of this neighbour, or a chain restarted) a step inside one interval
  // is still framed by the sample's own beacon; one across beacons keeps the previous instant's
  // frame alone.
  const Instant& p = n.instants.back();  // a deque's push_back keeps references to its elements
  // The matcher's lists as it forms them: finite, in time order, inside [beacons_since_s, s).
  const auto well_formed = [&](const std::vector<MatchedSample::Beacon>& beacons) {
    double previous = s.beacons_since_s - kTimeEpsilon;
    for (const auto& x : beacons) {
      if (!(x.time_s >= previous && x.time_s < s.time_s && std::isfinite(x.yaw) && x.odometry.allFinite() &&
            x.variance >= 0.0 && std::isfinite(x.variance)))
        return false;
      previous = x.time_s + kTimeEpsilon;
    }
    return true;
  };
  const bool lists = s.beacons_since_s <= p.time_s + kTimeEpsilon && p.rx_segment == s.rx_segment &&
                     p.tx_segment == s.tx_segment && s.rx_segment != 0 && s.tx_segment != 0 &&
                     well_formed(s.rx_beacons) && well_formed(s.tx_beacons);
  static const std::vector<MatchedSample::Beacon> kNone;
  const std::vector<MatchedSample::Beacon>& rx_beacons = lists ? s.rx_beacons : kNone;
  const std::vector<MatchedSample::Beacon>& tx_beacons = lists ? s.tx_beacons : kNone;
  // A vehicle's state at t in (p, s): its beacon there, or interpolated between its known states
  // (p, its beacons, s) as the matcher interpolates between beacons.
  const auto state_at = [&](const std::vector<MatchedSample::Beacon>& beacons, const Side& from, const Side& to,
                            double t) {
    Side a = from, b = to;
    for (const auto& x : beacons) {
      if (x.time_s <= p.time_s + kTimeEpsilon) continue;
      const Side here{x.time_s, x.yaw, x.odometry, x.variance};
      if (x.time_s <= t + kTimeEpsilon) a = here;
      else {
        b = here;
        break;
      }
    }
    if (std::abs(a.time_s - t) <= kTimeEpsilon) return a;
    const double f = (t - a.time_s) / (b.time_s - a.time_s);
    return Side{t, wrap_pi(a.yaw + f * angle_diff(a.yaw, b.yaw)), a.odometry + f * (b.odometry - a.odometry),
                a.variance + f * (b.variance - a.variance)};
  };
  // The frame of a step leaving time u: the vehicle's latest beacon at or before u; before its
  // first beacon since p, the sample's own frame when that begins at or before u.
  const auto frame = [&](const std::vector<MatchedSample::Beacon>& beacons, double u, double sample_frame_time,
                         double sample_frame_yaw, double* yaw) {
    double t = std::numeric_limits<double>::quiet_NaN();
    for (const auto& x : beacons) {
      if (x.time_s > u + kTimeEpsilon) break;
      t = x.time_s;
      *yaw = x.yaw;
    }
    if (std::isnan(t) && sample_frame_time <= u + kTimeEpsilon) {
      t = sample_frame_time;
      *yaw = sample_frame_yaw;
    }
    return t;
  };
  const auto link = [&](const Instant& u, Instant& w) {
    const Eigen::Vector2d rx_d = w.rx_odometry - u.rx_odometry, tx_d = w.tx_odometry - u.tx_odometry;
    w.rx_step = rot(-u.rx_yaw) * rx_d;
    w.tx_step = rot(-u.tx_yaw) * tx_d;
    double rx_yaw = 0.0, tx_yaw = 0.0;
    w.rx_frame_time_s = frame(rx_beacons, u.time_s, s.rx_odometry_frame_time_s, s.rx_odometry_frame_yaw, &rx_yaw);
    w.tx_frame_time_s = frame(tx_beacons, u.time_s, s.tx_odometry_frame_time_s, s.tx_odometry_frame_yaw, &tx_yaw);
    w.rx_framed_step = rot(-rx_yaw) * rx_d;
    w.tx_framed_step = rot(-tx_yaw) * tx_d;
  };
  // Bridge times: either vehicle's beacons strictly between p and s.
  std::vector<double> times;
  for (const auto* beacons : {&rx_beacons, &tx_beacons})
    for (const auto& x : *beacons)
      if (x.time_s > p.time_s + kTimeEpsilon && x.time_s < s.time_s - kTimeEpsilon) times.push_back(x.time_s);
  std::sort(times.begin(), times.end());
  const Side rx_p{p.time_s, p.rx_yaw, p.rx_odometry, p.rx_odometry_variance},
      tx_p{p.time_s, p.tx_yaw, p.tx_odometry, p.tx_odometry_variance};
  const Side rx_s{s.time_s, s.rx_yaw, s.rx_odometry, s.rx_odometry_variance},
      tx_s{s.time_s, s.tx_yaw, s.tx_odometry, s.tx_odometry_variance};
  double last = p.time_s;
  for (double t : times) {
    if (t <= last + kTimeEpsilon) continue;  // both vehicles' beacons at one time: one bridge
    last = t;
    const Side rx = state_at(rx_beacons, rx_p, rx_s, t), tx = state_at(tx_beacons, tx_p, tx_s, t);
    Instant b{t, rx.yaw, tx.yaw, rx.odometry, tx.odometry, s.rx_segment, s.tx_segment, rx.variance, tx.variance, {}};
    link(n.instants.back(), b);
    n.instants.push_back(std::move(b));
  }
  link(n.instants.back(), next);
  n.instants.push_back(std::move(next));
}

void WindowPoseEstimator::update(std::uint32_t id, Neighbour& n, std::vector<RelativePoseEstimate>& out) {
  const double t_ref = n.instants.back().time_s;
  if (t_ref - n.last_update_s < options_.update_period_s - kPeriodSlack) return;
  n.last_update_s = t_ref;
  ++stats_.updates;
  estimate_window(id, n, out);
  if (options_.snapshot) estimate_snapshot(id, n, out);
}

bool WindowPoseEstimator::accept(const WindowEstimator::Result& r, const char* method, double t, std::uint32_t ego,
                                 std::uint32_t neighbour, std::vector<RelativePoseEstimate>& out) {
  switch (r.status) {
    case WindowEstimator::Status::ok:
    case WindowEstimator::Status::ambiguous: break;
    case WindowEstimator::Status::degenerate: ++stats_.degenerate; return false;
    case WindowEstimator::Status::not_converged: ++stats_.not_converged; return false;
    case WindowEstimator::Status::no_observations: ++stats_.no_observations; return false;
  }
  if (!fits_well(r, options_.max_chi2_per_dof)) {
    ++stats_.poor_fit;
    return false;
  }
  const double dof = r.degrees_of_freedom;
  const double variance_factor =
      options_.scale_covariance_by_chi2 && dof > 0.0
          ? std::max(1.0, (r.chi2 - options_.covariance_chi2_allowance_sigmas * std::sqrt(2.0 * dof)) / dof)
          : 1.0;
  const Eigen::Matrix3d covariance = variance_factor * r.covariance;
  // The worst axis of the position covariance: readings near the noise floor fit a pose 100 m
  // away about as well as the true one, and say so through a covariance of metres.
  if (!(worst_position_sigma(covariance) <= options_.max_position_sigma_m)) {
    ++stats_.uncertain;
    return false;
  }
  RelativePoseEstimate e;
  e.time_s = t;
  e.ego_station_id = ego;
  e.neighbour_station_id = neighbour;
  e.position_body = r.state.position;
  e.relative_yaw = wrap_pi(r.state.heading);
  e.covariance = covariance.topLeftCorner<2, 2>();
  e.method = method;
  e.candidates = 1 + static_cast<int>(r.alternatives.size());
  e.status = r.status == WindowEstimator::Status::ok ? "ok" : "ambiguous";
  if (r.status == WindowEstimator::Status::ambiguous) ++stats_.ambiguous;
  ++stats_.solved;
  out.push_back(std::move(e));
  return true;
}

void WindowPoseEstimator::estimate_window(std::uint32_t id, Neighbour& n, std::vector<RelativePoseEstimate>& out) {
  const Instant& ref = n.instants.back();
  const double t_ref = ref.time_s;
  // Back from the reference instant while both odometry chains continue and inside the window.
  std::size_t first = n.instants.size() - 1;
  const bool chained = ref.rx_segment != 0 && ref.tx_segment != 0;
  while (chained && first > 0) {
    const Instant& p = n.instants[first - 1];
    if (p.time_s < t_ref - options_.window_s - kTimeEpsilon || p.rx_segment != ref.rx_segment ||
        p.tx_segment != ref.tx_segment)
      break;
    --first;
  }
  // Both vehicles' motion from the pseudo-beacons of instants [from, end).
  auto beacons_from = [&](std::size_t from, std::vector<BeaconSample>* ego_b, std::vector<BeaconSample>* nb_b) {
    ego_b->clear();
    nb_b->clear();
    ego_b->reserve(n.instants.size() - from);
    nb_b->reserve(n.instants.size() - from);
    // A step goes in its beacon's frame when that beacon lies inside the window, where the
    // smoothing polynomial knows the heading: before it, an extrapolated heading would turn it.
    const double start = n.instants[from].time_s - kTimeEpsilon;
    const auto set = [&](BeaconSample* b, const Eigen::Vector2d& step, const Eigen::Vector2d& framed, double t) {
      const bool inside = t >= start;  // false for NaN
      b->displacement = inside ? framed : step;
      if (inside) b->displacement_frame_time_s = t;
    };
    for (std::size_t k = from; k < n.instants.size(); ++k) {
      const Instant& i = n.instants[k];
      BeaconSample eb, nb;
      eb.time_s = nb.time_s = i.time_s;
      eb.yaw = i.rx_yaw;
      nb.yaw = i.tx_yaw;
      if (k > from) {
        set(&eb, i.rx_step, i.rx_framed_step, i.rx_frame_time_s);
        set(&nb, i.tx_step, i.tx_framed_step, i.tx_frame_time_s);
      }
      ego_b->push_back(eb);
      nb_b->push_back(nb);
    }
  };
  // One compass reading per compass_period_s, interpolated to every instant: counted once each,
  // the white noise per pseudo-beacon is sigma x sqrt(instants per reading).
  auto white_per_instant = [&](std::size_t from) {
    const double span = t_ref - n.instants[from].time_s;
    const double instants = static_cast<double>(n.instants.size() - from);
    const double readings = std::min(instants, 1.0 + span / options_.compass_period_s);
    return options_.compass_white_sigma_rad * std::sqrt(instants / readings);
  };
  // The smoothing polynomial must explain the headings to within the compass noise; a turn it
  // cannot follow (a sharp one, SUMO's kinks at junctions) gets a cubic, then a window halved
  // until it does (at most twice): an unmodelled heading change costs more than fewer readings.
  std::vector<BeaconSample> ego_beacons, nb_beacons;
  LocalTrajectory::Options topt = options_.trajectory;
  std::optional<LocalTrajectory> ego_opt, nb_opt;
  for (int halvings = 0;;) {
    beacons_from(first, &ego_beacons, &nb_beacons);
    ego_opt.emplace(ego_beacons, t_ref, topt);
    nb_opt.emplace(nb_beacons, t_ref, topt);
    // The residuals of interpolated readings scatter by at most one reading's sigma.
    const double limit = options_.max_heading_residual_factor * options_.compass_white_sigma_rad;
    if (std::max(ego_opt->heading_residual_rms(), nb_opt->heading_residual_rms()) <= limit) break;
    if (topt.heading_polynomial_degree < 3) {
      ++topt.heading_polynomial_degree;
      continue;
    }
    if (halvings == 2) break;
    ++halvings;
    topt = options_.trajectory;
    const double keep_from = t_ref - 0.5 * (t_ref - n.instants[first].time_s);
    while (first + 1 < n.instants.size() && n.instants[first].time_s < keep_from - kTimeEpsilon) ++first;
  }
  WindowProblem problem;
  std::size_t readings = 0;
  for (std::size_t k = first; k < n.instants.size(); ++k) readings += n.instants[k].readings.size();
  problem.observations.reserve(readings);
  for (std::size_t k = first; k < n.instants.size(); ++k)
    problem.observations.insert(problem.observations.end(), n.instants[k].readings.begin(), n.instants[k].readings.end());
  if (static_cast<int>(problem.observations.size()) < options_.min_window_readings) {
    ++stats_.too_few_readings;
    return;
  }
  const LocalTrajectory& ego_motion = *ego_opt;
  const LocalTrajectory& nb_motion = *nb_opt;
  const double white = white_per_instant(first);
  problem.neighbour = &n.config;
  problem.ego_motion = &ego_motion;
  problem.neighbour_motion = &nb_motion;
  problem.reference_time_s = t_ref;
  const double compass = angle_diff(ego_motion.smoothed_yaw(t_ref), nb_motion.smoothed_yaw(t_ref));
  // The estimator adds both compasses' white noise (through the smoothing polynomials, as
  // nuisance states); the prior's own sigma is the relative bias left after learning.
  problem.compass_white_sigma = white;
  // The odometry walk's rate over the window: what both vehicles' beacons declared, per second.
  const Instant& oldest = n.instants[first];
  const double span = t_ref - oldest.time_s;
  if (span > 0.0)
    problem.odometry_variance_rate = std::max(0.0, (ref.rx_odometry_variance - oldest.rx_odometry_variance) +
                                                       (ref.tx_odometry_variance - oldest.tx_odometry_variance)) /
                                     span;
  problem.heading_prior_mean = n.bias.prior_mean(compass);
  problem.heading_prior_sigma = n.bias.sigma_rad();
  const double compass_white_variance =
      ego_motion.coefficient_covariance(white)(0, 0) + nb_motion.coefficient_covariance(white)(0, 0);

  ++stats_.fits;
  std::optional<WindowEstimator::Result> result;
  if (n.previous && t_ref - n.previous->time_s <= options_.warm_start_max_age_s &&
      n.previous->time_s >= ego_beacons.front().time_s - kTimeEpsilon) {
    // The tracker's update: a few Gauss-Newton steps from the carried full state when it is
    // still this window's minimum, the full search from the carried starts otherwise.
    WindowEstimator::Carried carried;
    carried.state = carry_relative_state(n.previous->state, n.previous->time_s, ego_motion, nb_motion);
    for (const auto& a : n.previous->alternatives)
      carried.alternatives.push_back(carry_relative_state(a, n.previous->time_s, ego_motion, nb_motion));
    carried.nuisance = n.previous->nuisance;
    result = solver_.update(problem, carried);
    if (!usable(*result) || !fits_well(*result, options_.max_chi2_per_dof)) result.reset();
  }
  if (!result) result = solver_.estimate(problem);
  const WindowEstimator::Result& r = *result;
  const bool published = accept(r, "window", t_ref, n.ego_station_id, id, out);
  if (options_.on_fit)
    options_.on_fit({"window", t_ref, n.ego_station_id, id, solver_, problem, r, published, compass,
                     std::sqrt(options_.heading_bias_prior_sigma_rad * options_.heading_bias_prior_sigma_rad +
                               compass_white_variance)});
  if (published) {
    n.previous = Previous{t_ref, r.state, r.alternatives, r.nuisance};
    if (r.status == WindowEstimator::Status::ok && explains_readings(r, options_.bias_learning_max_chi2_sigmas))
      n.bias.update(t_ref, compass, r.heading_prior_sigma, r.state.heading, r.heading_information_from_light,
                    compass_white_variance);
  } else if (r.status == WindowEstimator::Status::ok && fits_well(r, options_.max_chi2_per_dof)) {
    // Too uncertain to publish (a far or faint neighbour), but the window's unique minimum all the
    // same: the next window tracks it rather than searching the fan again, which is what a faint
    // link costs most (tracking checks the carried state against the new window's readings, and
    // searches when it is not their minimum).
    n.previous = Previous{t_ref, r.state, r.alternatives, r.nuisance};
  } else {
    n.previous.reset();
  }
}

void WindowPoseEstimator::estimate_snapshot(std::uint32_t id, Neighbour& n, std::vector<RelativePoseEstimate>& out) {
  const Instant& ref = n.instants.back();
  if (static_cast<int>(ref.readings.size()) < options_.min_snapshot_readings) return;
  BeaconSample eb, nb;
  eb.time_s = nb.time_s = ref.time_s;
  eb.yaw = ref.rx_yaw;
  nb.yaw = ref.tx_yaw;
  const LocalTrajectory ego_motion({eb}, ref.time_s, options_.trajectory);
  const LocalTrajectory nb_motion({nb}, ref.time_s, options_.trajectory);
  WindowProblem problem;
  problem.neighbour = &n.config;
  problem.ego_motion = &ego_motion;
  problem.neighbour_motion = &nb_motion;
  problem.observations = ref.readings;
  problem.reference_time_s = ref.time_s;
  const double compass = angle_diff(ref.rx_yaw, ref.tx_yaw);
  problem.heading_prior_mean = n.bias.prior_mean(compass);
  problem.heading_prior_sigma = n.bias.sigma_rad();
  problem.compass_white_sigma = options_.compass_white_sigma_rad;  // one reading each: sqrt(2) x white
  ++stats_.fits;
  // Like the window, a snapshot tracks its previous one when the odometry chains between their
  // instants continue: a few Gauss-Newton steps instead of the fan of starts, which falls back to
  // the full search when the carried state is not this instant's minimum (or was ambiguous).
  std::optional<WindowEstimator::Result> result;
  const auto& prev = n.previous_snapshot;
  if (prev && ref.time_s - prev->at.time_s <= options_.warm_start_max_age_s && ref.rx_segment != 0 &&
      ref.tx_segment != 0 && prev->at.rx_segment == ref.rx_segment && prev->at.tx_segment == ref.tx_segment) {
    WindowEstimator::Carried carried;
    carried.state = carry_between_instants(prev->state, prev->at, ref);
    for (const auto& a : prev->alternatives) carried.alternatives.push_back(carry_between_instants(a, prev->at, ref));
    result = solver_.update(problem, carried);
    if (!usable(*result) || !fits_well(*result, options_.max_chi2_per_dof)) result.reset();
  }
  if (!result) result = solver_.estimate(problem);
  const WindowEstimator::Result& r = *result;
  const bool published = accept(r, "snapshot", ref.time_s, n.ego_station_id, id, out);
  // Both compasses' one reading each.
  if (options_.on_fit)
    options_.on_fit({"snapshot", ref.time_s, n.ego_station_id, id, solver_, problem, r, published, compass,
                     std::sqrt(options_.heading_bias_prior_sigma_rad * options_.heading_bias_prior_sigma_rad +
                               2.0 * options_.compass_white_sigma_rad * options_.compass_white_sigma_rad)});
  if (published) {
    Instant at = ref;
    at.readings.clear();
    n.previous_snapshot = PreviousSnapshot{std::move(at), r.state, r.alternatives};
  } else {
    n.previous_snapshot.reset();
  }
}

CompositeEstimator::CompositeEstimator(std::vector<std::unique_ptr<PoseEstimator>> estimators)
    : estimators_(std::move(estimators)) {
  if (estimators_.empty()) throw std::invalid_argument("CompositeEstimator: no estimators");
  for (const auto& e : estimators_)
    if (!e) throw std::invalid_argument("CompositeEstimator: a null estimator in the list");
}

std::vector<RelativePoseEstimate> CompositeEstimator::add(const MatchedSample& sample) {
  ++samples_;
  std::vector<RelativePoseEstimate> out;
  for (auto& e : estimators_) {
    auto poses = e->add(sample);
    out.insert(out.end(), std::make_move_iterator(poses.begin()), std::make_move_iterator(poses.end()));
  }
  return out;
}

void CompositeEstimator::forget(std::uint32_t neighbour) {
  for (auto& e : estimators_) e->forget(neighbour);
}

void CompositeEstimator::reset() {
  for (auto& e : estimators_) e->reset();
}

EstimatorStats CompositeEstimator::stats() const {
  EstimatorStats sum;
  for (const auto& e : estimators_) sum += e->stats();
  sum.samples = samples_;
  return sum;
}

}  // namespace v2vlp::participants
