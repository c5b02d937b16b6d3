#include "v2vlp/participants/frame_matcher.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::participants {

namespace {

bool finite(double v) { return std::isfinite(v); }
bool finite(const Eigen::Vector2d& v) { return v.allFinite(); }

double steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string describe(const PhotodiodeData& s) {
  std::ostringstream os;
  os << "photodiode sample t=" << s.time_s << " s (rx " << s.rx_station_id << " detector " << s.detector_id
     << ", tx " << s.tx_station_id << " led " << s.led_id << ")";
  return os.str();
}

// Why no Channel forms from this (finite, positive) emitter and some ego detector, if none does.
std::optional<RejectReason> channel_out_of_range(const Emitter& emitter, const VehicleConfig& ego) {
  for (const auto& d : ego.detectors) {
    try {
      (void)Channel(emitter, d.detector);
    } catch (const std::invalid_argument&) {
      // Every factor is finite and > 0 here: the product overflowed when its logarithm is > 0.
      const double log_k = std::log(emitter.power_w) + std::log(emitter.lambertian_order + 1.0) +
                           std::log(d.detector.area_m2) + std::log(d.detector.gain);
      return log_k > 0.0 ? RejectReason::non_finite : RejectReason::non_positive;
    }
  }
  return std::nullopt;
}

}  // namespace

BeaconData make_beacon(const VehicleConfig& vehicle, double time_s, double heading_deg,
                       const Eigen::Vector2d& displacement_m, double displacement_std_m) {
  BeaconData b;
  b.station_id = vehicle.station_id;
  b.time_s = time_s;
  b.heading_deg = heading_deg;
  b.displacement_m = displacement_m;
  b.displacement_std_m = displacement_std_m;
  b.length_m = vehicle.length_m;
  b.width_m = vehicle.width_m;
  b.emitters = vehicle.emitters;
  return b;
}

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::non_finite: return "non_finite";
    case RejectReason::non_positive: return "non_positive";
    case RejectReason::heading_out_of_range: return "heading_out_of_range";
    case RejectReason::out_of_order: return "out_of_order";
    case RejectReason::duplicate: return "duplicate";
    case RejectReason::stale: return "stale";
    case RejectReason::gap: return "gap";
    case RejectReason::unknown_neighbour: return "unknown_neighbour";
    case RejectReason::unknown_emitter: return "unknown_emitter";
    case RejectReason::unknown_detector: return "unknown_detector";
    case RejectReason::wrong_receiver: return "wrong_receiver";
    case RejectReason::no_own_heading: return "no_own_heading";
    case RejectReason::overflow: return "overflow";
    case RejectReason::count_: break;
  }
  return "unknown";
}

std::uint64_t InputStats::rejected_total() const {
  std::uint64_t n = 0;
  for (auto c : rejected) n += c;
  return n;
}

LogSink stderr_log_sink() {
  return [](const std::string& line) { std::cerr << line << '\n'; };
}

RejectLog::RejectLog(LogSink sink, double min_interval_s, Clock clock, std::size_t max_keys)
    : sink_(std::move(sink)), min_interval_s_(min_interval_s), clock_(std::move(clock)), max_keys_(max_keys) {
  if (!clock_) clock_ = steady_seconds;
}

void RejectLog::report(RejectReason reason, std::uint32_t station_id, const std::string& detail) {
  emit(static_cast<int>(reason), station_id,
       std::string("v2vlp: rejected (") + to_string(reason) + ", station " + std::to_string(station_id) + "): " + detail);
}

void RejectLog::note(std::uint32_t station_id, const std::string& line) { emit(-1, station_id, line); }

void RejectLog::emit(int key_kind, std::uint32_t station_id, const std::string& line) {
  if (!sink_) return;
  const auto key = std::make_pair(key_kind, station_id);
  const double now = clock_();
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (entries_.size() >= max_keys_) return;
    entries_.emplace(key, Entry{now, 0});
    sink_(line);
    return;
  }
  Entry& e = it->second;
  if (now - e.last_logged < min_interval_s_) {
    ++e.suppressed;
    return;
  }
  sink_(line + " [" + std::to_string(e.suppressed) + " more since the last report]");
  e.last_logged = now;
  e.suppressed = 0;
}

FrameMatcher::FrameMatcher(VehicleConfig ego, FrameMatcherOptions options, LogSink log, RejectLog::Clock clock)
    : ego_(std::move(ego)), options_(options), log_(std::move(log), options.log_interval_s, std::move(clock)) {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("FrameMatcherOptions.") + field + " must be finite and > 0");
  };
  positive(options_.max_beacon_gap_s, "max_beacon_gap_s");
  positive(options_.history_s, "history_s");
  positive(options_.max_wait_s, "max_wait_s");
  if (!(std::isfinite(options_.log_interval_s) && options_.log_interval_s >= 0.0))
    throw std::invalid_argument("FrameMatcherOptions.log_interval_s must be finite and >= 0");
  if (options_.max_pending == 0) throw std::invalid_argument("FrameMatcherOptions.max_pending must be > 0");
  for (const auto& d : ego_.detectors) {
    try {
      d.detector.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("ego vehicle " + std::to_string(ego_.station_id) + " detector " +
                                  std::to_string(d.detector_id) + ": " + e.what());
    }
    if (!d.mount.allFinite() || !std::isfinite(d.boresight_rad))
      throw std::invalid_argument("ego vehicle " + std::to_string(ego_.station_id) + " detector " +
                                  std::to_string(d.detector_id) + ": mount and boresight must be finite");
  }
}

void FrameMatcher::reject(RejectReason reason, std::uint32_t station, const std::string& detail) {
  ++stats_.rejected[static_cast<std::size_t>(reason)];
  log_.report(reason, station, detail);
}

std::vector<std::uint32_t> FrameMatcher::neighbours() const {
  std::vector<std::uint32_t> ids;
  for (const auto& [id, st] : stations_)
    if (id != ego_.station_id) ids.push_back(id);
  return ids;
}

std::vector<MatchedSample> FrameMatcher::add_beacon(const BeaconData& b) {
  ++stats_.beacons_received;
  std::vector<MatchedSample> out;
  // Messages are built only for a rejection: most beacons pass every check.
  const auto what = [&] { return "beacon t=" + std::to_string(b.time_s) + " s"; };
  if (!finite(b.time_s) || !finite(b.heading_deg) || (b.displacement_available() && !finite(b.displacement_m)) ||
      !finite(b.displacement_std_m) || !finite(b.odometer_variance_m2) ||
      (b.odometer_available() && !finite(b.odometer_m))) {
    reject(RejectReason::non_finite, b.station_id, what() + ": time, heading, displacement or odometer is NaN/inf");
    return out;
  }
  if (!(b.heading_deg >= 0.0 && b.heading_deg < 360.0)) {
    reject(RejectReason::heading_out_of_range, b.station_id,
           what() + ": heading_deg " + std::to_string(b.heading_deg) + " outside [0, 360) (360.1: unavailable)");
    return out;
  }
  const bool ego = b.station_id == ego_.station_id;
  // A neighbour's beacon outside the ego's history (older, or newer by as much: another clock)
  // brackets none of the ego's samples.
  if (!ego && reference_known() && std::abs(b.time_s - reference_time()) > options_.history_s) {
    reject(RejectReason::stale, b.station_id,
           what() + ": more than history_s from the ego's clock (" + std::to_string(reference_time()) + " s)");
    return out;
  }
  auto last = last_beacon_time_.find(b.station_id);
  if (ego && ego_restart_ && last != last_beacon_time_.end()) {
    // The ego's previous beacon jumped back by more than history_s: a restarted clock when this
    // one continues from it, a late straggler when this one continues the old time line.
    const BeaconData candidate = *ego_restart_;
    ego_restart_.reset();
    if (b.time_s > candidate.time_s && last->second - b.time_s > options_.history_s) {
      restart_station(b.station_id, last->second, candidate.time_s);
      accept_beacon(candidate, out);
      accept_beacon(b, out);
      return out;
    }
    reject(RejectReason::stale, b.station_id,
           "beacon t=" + std::to_string(candidate.time_s) + " s: older than the history, and the next beacon is not");
  }
  if (last != last_beacon_time_.end() && b.time_s <= last->second) {
    if (last->second - b.time_s <= options_.history_s) {
      reject(b.time_s == last->second ? RejectReason::duplicate : RejectReason::out_of_order, b.station_id,
             what() + " not after the previous beacon at " + std::to_string(last->second) + " s");
      return out;
    }
    if (ego) {
      ego_restart_ = b;  // judged with the next beacon
      return out;
    }
    restart_station(b.station_id, last->second, b.time_s);
  }
  accept_beacon(b, out);
  return out;
}

void FrameMatcher::accept_beacon(const BeaconData& b, std::vector<MatchedSample>& out) {
  const auto what = [&] { return "beacon t=" + std::to_string(b.time_s) + " s"; };
  const bool ego = b.station_id == ego_.station_id;
  last_beacon_time_[b.station_id] = b.time_s;
  ++stats_.beacons_accepted;

  Station& st = stations_[b.station_id];
  // Emitters: drop the invalid ones (counted), keep the beacon and the valid ones. Into a buffer
  // that swaps with the station's list: no allocation per beacon once both have their capacity.
  std::vector<MountedEmitter>& emitters = emitter_scratch_;
  emitters.clear();
  for (const auto& e : b.emitters) {
    const auto led = [&] { return what() + " led " + std::to_string(e.led_id); };
    // The channel constants of an LED this station already described alike were checked then.
    const bool checked = std::any_of(st.emitters.begin(), st.emitters.end(), [&](const MountedEmitter& k) {
      return k.emitter.power_w == e.emitter.power_w && k.emitter.lambertian_order == e.emitter.lambertian_order;
    });
    if (!finite(e.emitter.power_w) || !finite(e.emitter.lambertian_order) || !finite(e.mount) ||
        !finite(e.boresight_rad)) {
      reject(RejectReason::non_finite, b.station_id, led() + ": a NaN/inf parameter");
    } else if (e.emitter.power_w <= 0.0 || e.emitter.lambertian_order <= 0.0) {
      reject(RejectReason::non_positive, b.station_id, led() + ": power_w and lambertian_order must be > 0");
    } else if (const auto bad = checked ? std::optional<RejectReason>{} : channel_out_of_range(e.emitter, ego_)) {
      // Valid factors whose product K = P_t A g (m+1) / 2pi with an ego photodiode under- or
      // overflows: the estimators' Channel would throw on it.
      reject(*bad, b.station_id, led() + ": its channel constant with the ego's photodiodes under- or overflows");
    } else {
      emitters.push_back(e);
    }
  }
  st.emitters.swap(emitters);

  const double yaw = heading_deg_to_yaw(b.heading_deg);
  // After a gap the odometry chain restarts (the displacement spans lost beacons); the bracket
  // across the gap stays, so that samples inside it are rejected as "gap", not "stale".
  // The beacon's own odometer travels with its record: the next beacon of the same epoch is
  // differenced against it.
  const auto record = [&](Eigen::Vector2d odometry, std::uint64_t segment, double variance) {
    BeaconRecord r{b.time_s, yaw, odometry, segment, variance};
    r.has_odometer = b.odometer_available();
    r.odometer = b.odometer_m;
    r.odometer_variance = b.odometer_variance_m2;
    r.odometer_epoch = b.odometer_epoch;
    st.beacons.push_back(r);
  };
  if (st.beacons.empty() || b.time_s - st.beacons.back().time_s > options_.max_beacon_gap_s) {
    record(Eigen::Vector2d::Zero(), next_segment_++, 0.0);
  } else {
    BeaconRecord& prev = st.beacons.back();
    // The odometry since the previous beacon received: the odometers' difference when both have
    // one of the same epoch (right even when beacons between them were lost), else this beacon's
    // displacement, which is relative to the previous beacon *sent* (wrong after a loss, which
    // an odometer-less producer leaves the receiver no way to see).
    const bool odometer = b.odometer_available() && prev.has_odometer && prev.odometer_epoch == b.odometer_epoch;
    if (odometer || b.displacement_available()) {
      // The interval before the previous beacon had no odometry: a new chain starts at it, since
      // this odometry is relative to it.
      if (prev.segment == 0) {
        prev.odometry = Eigen::Vector2d::Zero();
        prev.segment = next_segment_++;
        prev.variance = 0.0;
      }
      const Eigen::Vector2d odometry =
          odometer ? Eigen::Vector2d(prev.odometry + (b.odometer_m - prev.odometer))
                   : Pose2{prev.odometry, prev.yaw}.to_world(b.displacement_m);
      const double variance = prev.variance + (odometer ? std::max(0.0, b.odometer_variance_m2 - prev.odometer_variance)
                                                        : b.displacement_std_m * b.displacement_std_m);
      if (odometry.allFinite() && std::isfinite(variance)) {
        record(odometry, prev.segment, variance);
      } else {
        // A displacement (or its uncertainty) so large that the integrated position overflows:
        // no odometry across it.
        reject(RejectReason::non_finite, b.station_id, what() + ": its displacement overflows the odometry");
        record(Eigen::Vector2d::Zero(), 0, 0.0);
      }
    } else {
      record(Eigen::Vector2d::Zero(), 0, 0.0);
    }
  }
  while (st.beacons.size() > 2 && st.beacons[1].time_s < b.time_s - options_.history_s) st.beacons.pop_front();

  // The reference advances with the ego's beacons (any station's before the ego's first);
  // neighbours are judged against it when it does.
  const double reference = reference_time();
  newest_beacon_time_ = std::max(newest_beacon_time_, b.time_s);
  if (ego) {
    ego_seen_ = true;
    ego_time_ = b.time_s;  // increasing, or a restart
  }
  const std::uint64_t expired = stats_.neighbours_expired;
  if (reference_time() > reference) forget_old_stations(reference_time());
  // A neighbour's beacon changes only its own bracket: the samples of other neighbours that wait
  // stay waiting. The ego's beacon, or a station forgotten, may change any of them.
  const bool all = ego || !ego_seen_ || stats_.neighbours_expired != expired;
  drain_pending(out, all ? std::nullopt : std::optional<std::uint32_t>(b.station_id));
}

void FrameMatcher::forget_old_stations(double reference) {
  for (auto it = stations_.begin(); it != stations_.end();) {
    const double newest = it->second.beacons.back().time_s;
    if (it->first != ego_.station_id && std::abs(newest - reference) > options_.history_s) {
      ++stats_.neighbours_expired;
      ended_.push_back({it->first, EndReason::expired});
      const std::uint32_t id = it->first;
      ++it;
      drop_station(id);
    } else {
      ++it;
    }
  }
}

void FrameMatcher::restart_station(std::uint32_t id, double last_s, double now_s) {
  ++stats_.time_resets;
  log_.note(id, "v2vlp: station " + std::to_string(id) + "'s clock jumped back from " + std::to_string(last_s) +
                    " s to " + std::to_string(now_s) + " s (more than history_s): its history restarts");
  stations_.erase(id);
  last_beacon_time_.erase(id);
  last_matched_time_.erase(id);
  ended_.push_back({id, EndReason::time_reset});
  if (id == ego_.station_id) {
    // Everything is of the old time base: the neighbours' histories (their beacons are judged
    // against the ego's clock), the links (the samples are stamped by the ego's clock) and the
    // waiting samples. Their streams end with the ego's (one time reset, the ego's).
    stations_.clear();
    last_beacon_time_.clear();
    last_sample_time_.clear();
    last_matched_time_.clear();
    for (const auto& p : pending_)
      reject(RejectReason::stale, p.tx_station_id, describe(p) + ": waited across a restart of the ego's clock");
    pending_.clear();
    ego_time_ = now_s;
  }
  newest_beacon_time_ = now_s;
  for (const auto& [sid, st] : stations_) newest_beacon_time_ = std::max(newest_beacon_time_, st.beacons.back().time_s);
}

std::vector<FrameMatcher::StationEnd> FrameMatcher::take_ended() {
  std::vector<StationEnd> out;
  out.swap(ended_);
  return out;
}

bool FrameMatcher::forget(std::uint32_t id) {
  if (id == ego_.station_id) return false;  // the ego's beacons are the reference clock
  return drop_station(id);
}

bool FrameMatcher::drop_station(std::uint32_t id) {
  // Everything kept per neighbour goes (bounded memory for neighbours that left). Its waiting
  // samples are rejected (unknown_neighbour) at the next drain; a late sample of it finds no
  // beacons (unknown_neighbour), one of a neighbour that came back is older than its history.
  last_beacon_time_.erase(id);
  last_matched_time_.erase(id);
  for (auto it = last_sample_time_.begin(); it != last_sample_time_.end();)
    it = std::get<1>(it->first) == id ? last_sample_time_.erase(it) : std::next(it);
  return stations_.erase(id) > 0;
}

std::vector<MatchedSample> FrameMatcher::add_sample(const PhotodiodeData& s) {
  ++stats_.samples_received;
  std::vector<MatchedSample> out;
  if (!finite(s.time_s) || !finite(s.rss_w)) {
    reject(RejectReason::non_finite, s.tx_station_id, describe(s) + ": time or rss_w is NaN/inf");
    return out;
  }
  if (s.rss_w <= 0.0) {
    reject(RejectReason::non_positive, s.tx_station_id, describe(s) + ": rss_w must be > 0");
    return out;
  }
  if (s.rx_station_id != ego_.station_id) {
    reject(RejectReason::wrong_receiver, s.rx_station_id,
           describe(s) + ": this is vehicle " + std::to_string(ego_.station_id));
    return out;
  }
  if (!ego_.find_detector(s.detector_id)) {
    reject(RejectReason::unknown_detector, s.tx_station_id, describe(s) + ": no such detector in the ego configuration");
    return out;
  }
  const auto link = std::make_tuple(s.detector_id, s.tx_station_id, s.led_id);
  auto last = last_sample_time_.find(link);
  if (last != last_sample_time_.end() && s.time_s <= last->second) {
    // Older than the history: a late straggler, or the ego's clock restarted and its beacon that
    // says so is still to come (the restart clears the links).
    const bool stale = last->second - s.time_s > options_.history_s;
    reject(stale ? RejectReason::stale : s.time_s == last->second ? RejectReason::duplicate : RejectReason::out_of_order,
           s.tx_station_id,
           describe(s) + " not after the link's previous sample at " + std::to_string(last->second) + " s");
    return out;
  }
  last_sample_time_[link] = s.time_s;

  // Samples that waited too long for their closing beacon are dropped first.
  while (!pending_.empty() && pending_.front().time_s < s.time_s - options_.max_wait_s) {
    const PhotodiodeData& p = pending_.front();
    reject(RejectReason::gap, p.tx_station_id, describe(p) + ": no beacon closed its bracket within max_wait_s");
    pending_.pop_front();
  }
  MatchedSample m;
  switch (try_match(s, m)) {
    case Lookup::ok:
      ++stats_.samples_matched;
      out.push_back(std::move(m));
      break;
    case Lookup::pending:
      if (pending_.size() >= options_.max_pending) {
        reject(RejectReason::overflow, s.tx_station_id, describe(s) + ": too many samples waiting for beacons");
      } else {
        pending_.push_back(s);
      }
      break;
    case Lookup::rejected:
      break;
  }
  return out;
}

void FrameMatcher::drain_pending(std::vector<MatchedSample>& out, std::optional<std::uint32_t> only_tx) {
  // In place, in order: every beacon drains, and a deque built per call (as a swap partner) costs
  // an allocation even when nothing waits.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    MatchedSample m;
    const Lookup r = only_tx && pending_[i].tx_station_id != *only_tx ? Lookup::pending : try_match(pending_[i], m);
    switch (r) {
      case Lookup::ok:
        ++stats_.samples_matched;
        out.push_back(std::move(m));
        break;
      case Lookup::pending:
        if (kept != i) pending_[kept] = pending_[i];
        ++kept;
        break;
      case Lookup::rejected: break;
    }
  }
  pending_.resize(kept);
}

FrameMatcher::Lookup FrameMatcher::interpolate(std::uint32_t station_id, double t, StationState& out) {
  auto it = stations_.find(station_id);
  if (it == stations_.end() || it->second.beacons.empty()) return Lookup::rejected;  // caller names the reason
  const auto& beacons = it->second.beacons;
  if (t > beacons.back().time_s) return Lookup::pending;
  if (t < beacons.front().time_s) return Lookup::rejected;
  // First beacon at or after t, searched from the newest: samples arrive within a beacon period
  // or two of it, and the history holds history_s of beacons (60 at 20 Hz), twice per sample.
  std::size_t k = beacons.size() - 1;
  while (k > 0 && beacons[k - 1].time_s >= t) --k;
  constexpr double kNoFrame = std::numeric_limits<double>::quiet_NaN();
  if (beacons[k].time_s == t) {
    const BeaconRecord& b = beacons[k];
    out = {b.yaw, b.odometry, b.segment, b.variance, kNoFrame, b.yaw};
    // The odometry reaching b came through the interval before it, in that interval's frame; a
    // chain starting at b has none before it, and b's own frame holds what follows.
    if (b.segment != 0) {
      const bool chained = k > 0 && beacons[k - 1].segment == b.segment;
      const BeaconRecord& f = chained ? beacons[k - 1] : b;
      out.frame_time_s = f.time_s;
      out.frame_yaw = f.yaw;
    }
    return Lookup::ok;
  }
  const BeaconRecord& a = beacons[k - 1];
  const BeaconRecord& b = beacons[k];
  if (b.time_s - a.time_s > options_.max_beacon_gap_s) return Lookup::rejected;
  const double f = (t - a.time_s) / (b.time_s - a.time_s);
  out.yaw = wrap_pi(a.yaw + f * angle_diff(a.yaw, b.yaw));  // circular: 359 deg -> 1 deg turns 2 deg
  // b.segment == 0: no displacement over (a, b]; a.segment != b.segment: a chain restarted at b.
  if (b.segment != 0 && a.segment == b.segment) {
    out.odometry = a.odometry + f * (b.odometry - a.odometry);
    out.segment = b.segment;
    out.variance = a.variance + f * (b.variance - a.variance);
    out.frame_time_s = a.time_s;  // the interval's displacement was turned by a's compass
    out.frame_yaw = a.yaw;
  } else {
    out.odometry = Eigen::Vector2d::Zero();
    out.segment = 0;
    out.variance = 0.0;
    out.frame_time_s = kNoFrame;
    out.frame_yaw = out.yaw;
  }
  return Lookup::ok;
}

FrameMatcher::Lookup FrameMatcher::try_match(const PhotodiodeData& s, MatchedSample& m) {
  auto tx = stations_.find(s.tx_station_id);
  if (s.tx_station_id == ego_.station_id) {
    reject(RejectReason::unknown_neighbour, s.tx_station_id, describe(s) + ": the ego vehicle's own light");
    return Lookup::rejected;
  }
  if (tx == stations_.end()) {
    reject(RejectReason::unknown_neighbour, s.tx_station_id, describe(s) + ": no beacon from this station");
    return Lookup::rejected;
  }
  auto rx = stations_.find(ego_.station_id);
  if (rx == stations_.end()) {
    reject(RejectReason::no_own_heading, s.tx_station_id,
           describe(s) + ": no beacon of the ego vehicle " + std::to_string(ego_.station_id));
    return Lookup::rejected;
  }
  // Stale and gap first (definitive), waiting only when nothing rules the sample out.
  StationState txs{}, rxs{};
  bool wait = false;
  for (auto [station, state] : {std::make_pair(tx, &txs), std::make_pair(rx, &rxs)}) {
    const auto& beacons = station->second.beacons;
    if (s.time_s < beacons.front().time_s) {
      reject(RejectReason::stale, s.tx_station_id,
             describe(s) + ": older than station " + std::to_string(station->first) + "'s beacon history");
      return Lookup::rejected;
    }
    const Lookup r = interpolate(station->first, s.time_s, *state);
    if (r == Lookup::rejected) {
      reject(RejectReason::gap, s.tx_station_id,
             describe(s) + ": station " + std::to_string(station->first) + "'s bracketing beacons are too far apart");
      return Lookup::rejected;
    }
    if (r == Lookup::pending) wait = true;
  }
  if (wait) return Lookup::pending;

  const MountedEmitter* emitter = nullptr;
  for (const auto& e : tx->second.emitters)
    if (e.led_id == s.led_id) emitter = &e;
  if (!emitter) {
    reject(RejectReason::unknown_emitter, s.tx_station_id, describe(s) + ": the station's beacon lists no such LED");
    return Lookup::rejected;
  }
  m.time_s = s.time_s;
  m.rx_station_id = s.rx_station_id;
  m.detector_id = s.detector_id;
  m.tx_station_id = s.tx_station_id;
  m.led_id = s.led_id;
  m.rss_w = s.rss_w;
  m.tx_yaw = txs.yaw;
  m.rx_yaw = rxs.yaw;
  m.tx_odometry = txs.odometry;
  m.rx_odometry = rxs.odometry;
  m.tx_segment = txs.segment;
  m.rx_segment = rxs.segment;
  m.tx_odometry_variance = txs.variance;
  m.rx_odometry_variance = rxs.variance;
  m.tx_odometry_frame_time_s = txs.frame_time_s;
  m.rx_odometry_frame_time_s = rxs.frame_time_s;
  m.tx_odometry_frame_yaw = txs.frame_yaw;
  m.rx_odometry_frame_yaw = rxs.frame_yaw;
  m.emitter = *emitter;
  m.detector = *ego_.find_detector(s.detector_id);
  // The beacons since the neighbour's previous completed sample (MatchedSample::tx_beacons).
  auto last = last_matched_time_.find(s.tx_station_id);
  if (last == last_matched_time_.end()) {
    last_matched_time_.emplace(s.tx_station_id, s.time_s);
  } else if (s.time_s > last->second) {
    m.beacons_since_s = last->second;
    const auto since = [&](const Station& st, std::vector<MatchedSample::Beacon>& out) {
      const auto& bs = st.beacons;
      std::size_t k = bs.size();
      while (k > 0 && bs[k - 1].time_s >= s.time_s) --k;
      std::size_t j = k;
      while (j > 0 && bs[j - 1].time_s >= last->second) --j;
      for (; j < k; ++j) out.push_back({bs[j].time_s, bs[j].yaw, bs[j].odometry, bs[j].segment, bs[j].variance});
    };
    since(tx->second, m.tx_beacons);
    since(rx->second, m.rx_beacons);
    last->second = s.time_s;
  }
  return Lookup::ok;
}

}  // namespace v2vlp::participants
