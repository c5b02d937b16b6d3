#include "demo_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/participant.hpp"

namespace v2vlp::app {

namespace fs = std::filesystem;
namespace vp = v2vlp::participants;
namespace sb = v2vlp::sim_bridge;
using io::format_double;

std::atomic<bool> g_stop_requested{false};
extern "C" void v2vlp_demo_on_stop_signal(int) { g_stop_requested = true; }

void install_stop_signals() {
  std::signal(SIGINT, v2vlp_demo_on_stop_signal);
  std::signal(SIGTERM, v2vlp_demo_on_stop_signal);
}

// --- StagedDirectory ---

StagedDirectory::StagedDirectory(const std::string& final_dir)
    : final_(final_dir), staging_(final_dir + "/.partial-" + std::to_string(::getpid())) {
  std::error_code ec;
  fs::create_directories(staging_, ec);
  if (ec) throw std::runtime_error("cannot create directory '" + staging_ + "': " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  fs::remove_all(staging_, ec);  // after commit() only the empty directory is left
}

void StagedDirectory::commit() {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(staging_)) {
    const fs::path target = fs::path(final_) / entry.path().filename();
    fs::rename(entry.path(), target, ec);
    if (ec) throw std::runtime_error("cannot rename '" + entry.path().string() + "' to '" + target.string() + "': " + ec.message());
  }
  committed_ = true;
}

// --- LinksCsvSink ---

LinksCsvSink::LinksCsvSink(const std::string& path) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path_);
  out_ << "time_s,ego_station_id,neighbour_station_id\n";
}

void LinksCsvSink::on_photodiode_sample(const sb::PhotodiodeSample& s) {
  // Samples come in time order; several detectors and LEDs of one pair share a time.
  if (s.time_s != time_s_) {
    time_s_ = s.time_s;
    pairs_at_time_.clear();
  }
  // A fixed light is no neighbour: its readings are the roof photodiode's (fixes.csv).
  if (s.tx_station_id >= kFirstInfrastructureStationId) return;
  if (!pairs_at_time_.insert({s.rx_station_id, s.tx_station_id}).second) return;
  out_ << format_double(s.time_s) << ',' << s.rx_station_id << ',' << s.tx_station_id << '\n';
  ++rows_;
}

void LinksCsvSink::finish() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write error on " + path_);
}

namespace {
// Returns once `last` (guarded by mutex) is `idle` old, or after `limit`: DDS delivers on its
// own threads, so the last samples may arrive after the bridge's last step.
void drain_until_idle(std::mutex& mutex, const std::chrono::steady_clock::time_point& last,
                      std::chrono::milliseconds idle, std::chrono::milliseconds limit) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < limit) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (std::chrono::steady_clock::now() - last >= idle) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}
}  // namespace

// --- FixCsvRecorder ---

FixCsvRecorder::FixCsvRecorder(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& path)
    : path_(path), out_(path), last_(std::chrono::steady_clock::now()) {
  if (!out_) throw std::runtime_error("cannot write " + path_);
  out_ << kFixesCsvHeader << '\n';
  subscription_ = std::make_unique<vp::AbsolutePoseSubscription>(participant, [this](const msg::AbsolutePose& p) {
    const std::string row = fixes_csv_row(p);
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << row << '\n';
    ++rows_;
    last_ = std::chrono::steady_clock::now();
  });
}

FixCsvRecorder::~FixCsvRecorder() { subscription_.reset(); }

void FixCsvRecorder::drain(std::chrono::milliseconds idle, std::chrono::milliseconds limit) {
  drain_until_idle(mutex_, last_, idle, limit);
}

std::uint64_t FixCsvRecorder::rows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rows_;
}

void FixCsvRecorder::finish() {
  subscription_.reset();
  std::lock_guard<std::mutex> lock(mutex_);
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write error on " + path_);
}

// --- PoseCsvRecorder ---

const char* const kPosesCsvHeader =
    "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status,"
    "cov_xx,cov_xy,cov_yy,crlb_m,candidate_correct";

void append_pose_rows(const std::string& poses_path, const std::vector<evaluation::PoseRow>& rows) {
  if (rows.empty()) return;
  std::ifstream in(poses_path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + poses_path);
  const std::string tmp = poses_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << in.rdbuf();
    if (in.bad()) throw std::runtime_error("cannot read " + poses_path);
    const auto optional = [](const std::optional<double>& v) { return v ? format_double(*v) : std::string(); };
    for (const evaluation::PoseRow& p : rows) {
      out << format_double(p.time_s) << ',' << p.ego << ',' << p.neighbour << ','
          << (p.has_position ? format_double(p.x_forward_m) : std::string()) << ','
          << (p.has_position ? format_double(p.y_left_m) : std::string()) << ',' << optional(p.relative_heading_deg)
          << ',' << optional(p.range_m) << ',' << p.method << ',' << p.status << ',' << optional(p.cov_xx) << ','
          << optional(p.cov_xy) << ',' << optional(p.cov_yy) << ',' << optional(p.crlb_m) << ','
          << (p.candidate_correct ? (*p.candidate_correct ? "1" : "0") : "") << '\n';
    }
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  fs::rename(tmp, poses_path, ec);
  if (ec) throw std::runtime_error("cannot replace " + poses_path + " with " + tmp + ": " + ec.message());
}

// --- FitDiagnostics ---

namespace {
// Truth kept per vehicle: the services run behind the bridge by at most a few seconds of
// simulated time (their DDS queues); 30 s is far beyond that and a few kB per vehicle.
constexpr double kTruthHistoryS = 30.0;
// The chosen fit and the fit from the truth are one minimum when this close (FitDiagnostics::diagnose).
constexpr double kSameMinimumSigmas = 0.1;
constexpr double kSameMinimumFloorM = 1e-3;
}  // namespace

FitDiagnostics::Key FitDiagnostics::key(double t, std::uint32_t ego, std::uint32_t nb, const std::string& method) {
  return {ego, nb, method, std::llround(t * 1e6)};  // microseconds: sample times are multiples of ms
}

FitDiagnostics::Pending::Pending(const vp::WindowFitReport& r)
    : time_s(r.time_s), ego(r.ego_station_id), neighbour(r.neighbour_station_id), method(r.method), solver(r.solver),
      neighbour_config(*r.problem.neighbour), ego_motion(*r.problem.ego_motion),
      neighbour_motion(*r.problem.neighbour_motion), problem(r.problem), chosen(r.result.state.position),
      chosen_sigma_m(vp::worst_position_sigma(r.result.covariance)) {
  problem.neighbour = &neighbour_config;
  problem.ego_motion = &ego_motion;
  problem.neighbour_motion = &neighbour_motion;
}

void FitDiagnostics::on_step_end(double t) {
  std::vector<std::unique_ptr<Pending>> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_until_s_ = t;
    while (!pending_.empty() && pending_.front()->time_s <= t + 1e-9) {
      ready.push_back(std::move(pending_.front()));
      pending_.pop_front();
    }
  }
  for (const auto& p : ready) diagnose({p->time_s, p->ego, p->neighbour, p->method, p->solver, p->problem, p->chosen, p->chosen_sigma_m});
}

void FitDiagnostics::close() {
  std::deque<std::unique_ptr<Pending>> rest;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    rest.swap(pending_);
  }
  for (const auto& p : rest) diagnose({p->time_s, p->ego, p->neighbour, p->method, p->solver, p->problem, p->chosen, p->chosen_sigma_m});
}

void FitDiagnostics::on_ground_truth(const sb::GroundTruth& g) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& h = truth_[g.station_id];
  h.emplace_back(g.time_s, g.pose);
  while (!h.empty() && h.front().first < g.time_s - kTruthHistoryS) h.pop_front();
}

std::optional<Pose2> FitDiagnostics::truth_at(std::uint32_t station, double t) const {
  const auto it = truth_.find(station);
  if (it == truth_.end() || it->second.empty()) return std::nullopt;
  const auto& h = it->second;
  // Between two steps the bridge moves every vehicle linearly (position and yaw): the same here.
  const auto after = std::lower_bound(h.begin(), h.end(), t - 1e-9, [](const auto& e, double v) { return e.first < v; });
  if (after == h.end()) return std::nullopt;
  if (std::abs(after->first - t) < 1e-9) return after->second;
  if (after == h.begin()) return std::nullopt;
  const auto& a = *(after - 1);
  const auto& b = *after;
  const double f = (t - a.first) / (b.first - a.first);
  Pose2 p;
  p.position = (1.0 - f) * a.second.position + f * b.second.position;
  p.yaw = wrap_pi(a.second.yaw + f * angle_diff(a.second.yaw, b.second.yaw));
  return p;
}

void FitDiagnostics::on_fit(const vp::WindowFitReport& r) {
  if (!r.published) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (truth_until_s_ < r.time_s - 1e-9 && !closed_) {
      // Fits of one service come in time order, of several services nearly so: keep the queue
      // sorted by time so that a step's end takes exactly the fits it can diagnose.
      auto p = std::make_unique<Pending>(r);
      const auto at = std::upper_bound(pending_.begin(), pending_.end(), p->time_s,
                                       [](double t, const std::unique_ptr<Pending>& q) { return t < q->time_s; });
      pending_.insert(at, std::move(p));
      return;
    }
  }
  diagnose({r.time_s, r.ego_station_id, r.neighbour_station_id, r.method, r.solver, r.problem, r.result.state.position,
            vp::worst_position_sigma(r.result.covariance)});
}

void FitDiagnostics::diagnose(const Fit& f) {
  std::optional<Pose2> ego, nb;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ego = truth_at(f.ego, f.time_s);
    nb = truth_at(f.neighbour, f.time_s);
    if (!ego || !nb) {
      ++without_truth_;
      return;
    }
  }
  const RelativeState truth{ego->to_body(nb->position), wrap_pi(nb->yaw - ego->yaw)};
  const Eigen::Matrix3d bound = f.solver.crlb(f.problem, truth);
  Entry e;
  e.crlb_m = std::sqrt(bound(0, 0) + bound(1, 1));
  const auto from_truth = f.solver.estimate(f.problem, {truth});
  // One minimum, reached twice: the service's fit (tracked: within ~1e-2 of its sigma of the
  // minimum, WindowEstimator::Options::track_converged_sigmas) and the full procedure from the
  // truth. A tenth of the fit's sigma leaves ten times that; another minimum lies farther (the
  // ambiguity separation is 0.5 m, and a published fit's sigma is at most 1 m). A fixed 1 mm
  // called a third of the highway's near adjacent-lane fits wrong whose sigma was 0.3-1 m.
  const double same_minimum_m = std::max(kSameMinimumFloorM, kSameMinimumSigmas * f.chosen_sigma_m);
  e.candidate_correct = (from_truth.status == WindowEstimator::Status::ok ||
                         from_truth.status == WindowEstimator::Status::ambiguous) &&
                        (from_truth.state.position - f.chosen).norm() <= same_minimum_m;
  std::lock_guard<std::mutex> lock(mutex_);
  entries_[key(f.time_s, f.ego, f.neighbour, f.method)] = e;
}

const FitDiagnostics::Entry* FitDiagnostics::find(double t, std::uint32_t ego, std::uint32_t nb,
                                                  const std::string& method) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(key(t, ego, nb, method));
  return it == entries_.end() ? nullptr : &it->second;
}

std::uint64_t FitDiagnostics::without_truth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return without_truth_;
}

// --- PoseCsvRecorder ---

PoseCsvRecorder::PoseCsvRecorder(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& path,
                                 const FitDiagnostics* diagnostics)
    : path_(path), diagnostics_(diagnostics), out_(path), last_(std::chrono::steady_clock::now()) {
  if (!out_) throw std::runtime_error("cannot write " + path_);
  out_ << kPosesCsvHeader << '\n';
  subscription_ = std::make_unique<vp::RelativePoseSubscription>(participant, [this](const msg::RelativePose& p) {
    std::ostringstream row;
    row << format_double(p.time_s()) << ',' << p.ego_station_id() << ',' << p.neighbour_station_id() << ','
        << format_double(p.x_forward_m()) << ',' << format_double(p.y_left_m()) << ','
        << format_double(p.relative_heading_deg()) << ',' << format_double(p.range_m()) << ',' << p.method() << ','
        << p.status() << ',';
    if (p.covariance_available())
      row << format_double(p.covariance()[0]) << ',' << format_double(p.covariance()[1]) << ','
          << format_double(p.covariance()[3]);
    else
      row << ",,";
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(Row{p.time_s(), p.ego_station_id(), p.neighbour_station_id(), std::string(p.method()), row.str()});
    ++rows_;
    last_ = std::chrono::steady_clock::now();
  });
}

PoseCsvRecorder::~PoseCsvRecorder() { subscription_.reset(); }

void PoseCsvRecorder::drain(std::chrono::milliseconds idle, std::chrono::milliseconds limit) {
  drain_until_idle(mutex_, last_, idle, limit);
}

void PoseCsvRecorder::finish() {
  subscription_.reset();  // no callback runs after this
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Row& r : pending_) {
    out_ << r.text << ',';
    const FitDiagnostics::Entry* d = diagnostics_ ? diagnostics_->find(r.time_s, r.ego, r.neighbour, r.method) : nullptr;
    if (d) out_ << format_double(d->crlb_m) << ',' << (d->candidate_correct ? 1 : 0);
    else out_ << ',';
    out_ << '\n';
  }
  pending_.clear();
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write error on " + path_);
}

std::uint64_t PoseCsvRecorder::rows() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rows_;
}

// --- LocalizerPerVehicle ---

LocalizerPerVehicle::LocalizerPerVehicle(eprosima::fastdds::dds::DomainParticipant& participant,
                                         vp::LocalizationServiceOptions options)
    : participant_(participant), options_(std::move(options)) {}

LocalizerPerVehicle::~LocalizerPerVehicle() { clear(); }

void LocalizerPerVehicle::on_vehicle_appeared(const sb::VehicleAppeared& e) {
  services_[e.station_id] = std::make_unique<vp::LocalizationService>(participant_, e.config, options_);
  ++created_;
}

void LocalizerPerVehicle::on_vehicle_disappeared(const sb::VehicleDisappeared& e) {
  const auto it = services_.find(e.station_id);
  if (it == services_.end()) return;
  retire(*it->second);
  services_.erase(it);
}

void LocalizerPerVehicle::clear() {
  for (auto& [id, service] : services_) retire(*service);
  services_.clear();
}

namespace {
void add_stats(vp::ServiceStats& sum, const vp::ServiceStats& s) {
  sum.input.beacons_received += s.input.beacons_received;
  sum.input.beacons_accepted += s.input.beacons_accepted;
  sum.input.samples_received += s.input.samples_received;
  sum.input.samples_matched += s.input.samples_matched;
  for (std::size_t r = 0; r < vp::kRejectReasonCount; ++r) sum.input.rejected[r] += s.input.rejected[r];
  sum.input.time_resets += s.input.time_resets;
  sum.input.neighbours_expired += s.input.neighbours_expired;
  sum.estimator += s.estimator;
  sum.poses_published += s.poses_published;
  sum.publish_failures += s.publish_failures;
  sum.fixed_lights += s.fixed_lights;
  sum.absolute_poses_published += s.absolute_poses_published;
  sum.misbehaviour += s.misbehaviour;
  sum.neighbours_left += s.neighbours_left;
  sum.pose_instances_disposed += s.pose_instances_disposed;
}
}  // namespace

void LocalizerPerVehicle::retire(vp::LocalizationService& service) { add_stats(retired_, service.stats()); }

vp::ServiceStats LocalizerPerVehicle::totals() const {
  vp::ServiceStats sum = retired_;
  for (const auto& [id, service] : services_) add_stats(sum, service->stats());
  return sum;
}

// --- the loop ---

LoopResult run_bridge_loop(sb::Bridge& bridge, sb::TrafficSimulation& traffic, const CountingSink& counts,
                           const LoopOptions& options) {
  using clock = std::chrono::steady_clock;
  constexpr double kTimeEpsilonS = 1e-9;  // simulated times are sums of step lengths
  const double until = std::min(options.duration_s, traffic.end_time_s());
  const auto wall_start = clock::now();
  const double sim_start = bridge.time_s();
  auto last_print = wall_start;
  std::uint64_t samples_at_print = counts.samples();
  LoopResult result;
  auto note_warmup = [&] {
    if (result.warmed_up || bridge.time_s() < sim_start + options.warmup_s - kTimeEpsilonS) return;
    result.warmed_up = true;
    result.warmup_end_time_s = bridge.time_s();
    result.warmup_wall_s = std::chrono::duration<double>(clock::now() - wall_start).count();
    result.warmup_counters = bridge.counters();
  };
  note_warmup();
  while (bridge.time_s() < until - kTimeEpsilonS) {
    if (g_stop_requested) {
      result.interrupted = true;
      break;
    }
    // Traffic over: nothing left to simulate (a TraCI server would close the connection).
    if (result.steps > 0 && traffic.min_expected_vehicles() == 0) break;
    bridge.step();
    ++result.steps;
    note_warmup();
    if (options.realtime > 0.0) {
      const auto due = wall_start + std::chrono::duration_cast<clock::duration>(
                                        std::chrono::duration<double>((bridge.time_s() - sim_start) / options.realtime));
      std::this_thread::sleep_until(due);
    }
    const auto now = clock::now();
    const double since_print = std::chrono::duration<double>(now - last_print).count();
    if (since_print >= options.progress_interval_s) {
      const double rate = static_cast<double>(counts.samples() - samples_at_print) / since_print;
      std::cerr << options.label << "t = " << format_double(std::round(bridge.time_s() * 100.0) / 100.0) << " / "
                << format_double(until) << " s simulated, " << counts.vehicles() << " vehicles, "
                << static_cast<long long>(std::llround(rate)) << " photodiode samples/s" << std::endl;
      last_print = now;
      samples_at_print = counts.samples();
    }
  }
  result.end_time_s = bridge.time_s();
  result.wall_s = std::chrono::duration<double>(clock::now() - wall_start).count();
  return result;
}

int demo_domain_id(int index) {
  const int range = vp::kMaxDomainId + 1;
  return static_cast<int>((static_cast<long>(::getpid()) * 7 + index) % range);
}

void add_clock_options(boost::program_options::options_description& opts) {
  opts.add_options()
      ("unaligned-clocks",
       "each vehicle beacons at a phase of its own, drawn from the seed (unsynchronised clocks, as on "
       "real cars; the default)")
      ("aligned-clocks", "every vehicle beacons on one tick with the photodiode samples");
}

bool unaligned_clocks(const boost::program_options::variables_map& vm) {
  if (vm.count("unaligned-clocks") && vm.count("aligned-clocks"))
    throw std::invalid_argument("--unaligned-clocks and --aligned-clocks exclude each other");
  return vm.count("aligned-clocks") == 0;
}

}  // namespace v2vlp::app
