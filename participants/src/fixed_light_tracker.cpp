#include "v2vlp/participants/fixed_light_tracker.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace v2vlp::participants {

void FixedLightTrackerOptions::validate() const {
  receiver_noise.validate();
  if (!(max_position_sigma_m > 0.0))
    throw std::invalid_argument("FixedLightTrackerOptions.max_position_sigma_m must be > 0");
}

FixedLightStats& FixedLightStats::operator+=(const FixedLightStats& o) {
  readings += o.readings;
  invalid += o.invalid;
  wrong_detector += o.wrong_detector;
  late += o.late;
  duplicates += o.duplicates;
  instants += o.instants;
  fixes += o.fixes;
  degenerate += o.degenerate;
  not_converged += o.not_converged;
  no_observations += o.no_observations;
  uncertain += o.uncertain;
  return *this;
}

namespace {
const RoofDetector& roof_of(const VehicleConfig& ego) {
  if (!ego.roof)
    throw std::invalid_argument("FixedLightTracker: vehicle " + std::to_string(ego.station_id) +
                                " has no roof detector to see fixed lights with");
  return *ego.roof;
}
// Readings of one roof frame share a time stamp; this much apart they are one instant still
// (time stamps that went through a text log with 9 significant digits).
constexpr double kSameInstantS = 1e-6;
}  // namespace

FixedLightTracker::FixedLightTracker(const VehicleConfig& ego, std::vector<FixedLight> lights,
                                     FixedLightTrackerOptions options)
    : station_id_(ego.station_id),
      roof_id_(roof_of(ego).detector_id),
      options_((options.validate(), options)),
      locator_(std::move(lights), roof_of(ego).detector, roof_of(ego).height_m, options_.receiver_noise,
               options_.locator) {}

std::optional<AbsolutePoseEstimate> FixedLightTracker::add(const PhotodiodeData& s) {
  if (!std::isfinite(s.time_s) || !std::isfinite(s.rss_w)) {
    ++stats_.invalid;
    return std::nullopt;
  }
  if (s.detector_id != roof_id_) {
    ++stats_.wrong_detector;
    return std::nullopt;
  }
  std::optional<AbsolutePoseEstimate> fix;
  if (open_ && s.time_s < open_time_ - kSameInstantS) {
    ++stats_.late;
    return std::nullopt;
  }
  if (open_ && s.time_s > open_time_ + kSameInstantS) fix = close();
  if (!open_) {
    open_ = true;
    open_time_ = s.time_s;
  }
  for (const auto& r : readings_)
    if (r.light_id == s.tx_station_id) {
      ++stats_.duplicates;
      return fix;
    }
  readings_.push_back({s.tx_station_id, s.rss_w});
  ++stats_.readings;
  return fix;
}

std::optional<AbsolutePoseEstimate> FixedLightTracker::flush() { return open_ ? close() : std::nullopt; }

std::optional<AbsolutePoseEstimate> FixedLightTracker::close() {
  const FixedLightLocator::Result r = locator_.locate(readings_);
  const double time = open_time_;
  readings_.clear();
  open_ = false;
  ++stats_.instants;
  switch (r.status) {
    case FixedLightLocator::Status::ok: break;
    case FixedLightLocator::Status::degenerate: ++stats_.degenerate; return std::nullopt;
    case FixedLightLocator::Status::not_converged: ++stats_.not_converged; return std::nullopt;
    case FixedLightLocator::Status::no_observations: ++stats_.no_observations; return std::nullopt;
  }
  const double worst = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(r.covariance, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  if (!r.position.allFinite() || !(std::sqrt(worst) <= options_.max_position_sigma_m)) {
    ++stats_.uncertain;
    return std::nullopt;
  }
  ++stats_.fixes;
  AbsolutePoseEstimate e;
  e.station_id = station_id_;
  e.time_s = time;
  e.position = r.position;
  e.covariance = r.covariance;
  e.lights_used = r.lights_used;
  return e;
}

}  // namespace v2vlp::participants
