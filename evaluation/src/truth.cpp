#include "v2vlp/evaluation/truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::evaluation {

TruthTrajectories::TruthTrajectories(const std::vector<TruthRow>& rows, Options options) : options_(options) {
  if (!(std::isfinite(options.max_gap_s) && options.max_gap_s > 0.0))
    throw std::invalid_argument("TruthTrajectories: max_gap_s must be finite and > 0");
  if (!(std::isfinite(options.time_tolerance_s) && options.time_tolerance_s >= 0.0))
    throw std::invalid_argument("TruthTrajectories: time_tolerance_s must be finite and >= 0");
  for (const auto& r : rows) tracks_[r.station].push_back({r.time_s, r.east_m, r.north_m, r.yaw_rad});
  for (auto& [station, track] : tracks_) {
    (void)station;
    // Stable: of two rows with the same time (read_truth rejects those) the first one wins.
    std::stable_sort(track.begin(), track.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
  }
}

TruthTrajectories::Lookup TruthTrajectories::at(std::uint32_t station, double time_s) const {
  Lookup out;
  const auto it = tracks_.find(station);
  if (it == tracks_.end()) return out;
  const auto& track = it->second;
  const double tol = options_.time_tolerance_s;
  if (!std::isfinite(time_s) || time_s < track.front().t - tol || time_s > track.back().t + tol) {
    out.status = Status::outside_span;
    return out;
  }
  const double t = std::clamp(time_s, track.front().t, track.back().t);
  // First sample with time > t; the bracket is [hi - 1, hi].
  auto hi = std::upper_bound(track.begin(), track.end(), t, [](double v, const Sample& s) { return v < s.t; });
  const Sample* a;
  const Sample* b;
  if (hi == track.end()) {
    a = b = &track.back();  // t equals the last sample's time
  } else {
    b = &*hi;
    a = &*(hi - 1);
  }
  double s = 0.0;
  if (a != b) {
    if (b->t - a->t > options_.max_gap_s) {
      // Still exact at a sample time (within tolerance): no interpolation needed there.
      if (std::abs(time_s - a->t) <= tol) b = a;
      else if (std::abs(time_s - b->t) <= tol) a = b;
      else {
        out.status = Status::in_gap;
        return out;
      }
    }
    if (a != b) s = (t - a->t) / (b->t - a->t);
  }
  out.status = Status::ok;
  out.pose.position = Eigen::Vector2d(a->east + s * (b->east - a->east), a->north + s * (b->north - a->north));
  out.pose.yaw = wrap_pi(a->yaw + s * angle_diff(a->yaw, b->yaw));
  return out;
}

const char* to_string(TruthTrajectories::Status s) {
  switch (s) {
    case TruthTrajectories::Status::ok: return "ok";
    case TruthTrajectories::Status::unknown_station: return "unknown station";
    case TruthTrajectories::Status::outside_span: return "outside the truth's time span";
    case TruthTrajectories::Status::in_gap: return "in a gap of the truth";
  }
  return "?";
}

}  // namespace v2vlp::evaluation
