#pragma once
// Parts shared by `v2vlp bridge` and `v2vlp demo`: the bridge's stepping loop (pacing,
// progress, stop on a signal), output written under a staging name and renamed into place,
// the links.csv writer, the in-process relative-pose recorder, and one LocalizationService per
// simulated vehicle.

#include <atomic>
#include <chrono>
#include <deque>
#include <optional>
#include <tuple>
#include <vector>
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>

#include <boost/program_options.hpp>

#include "fixes_csv.hpp"
#include "v2vlp/evaluation/inputs.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include "v2vlp/sim_bridge/bridge.hpp"

namespace v2vlp::app {

// Set by SIGINT/SIGTERM once install_stop_signals() ran.
extern std::atomic<bool> g_stop_requested;
void install_stop_signals();

// Files are written into DIR/.partial-<pid>/ and renamed into DIR by commit(), so that an
// interrupted or failed run leaves no half-written file under its final name. Without commit()
// the destructor removes the staging directory.
class StagedDirectory {
 public:
  explicit StagedDirectory(const std::string& final_dir);  // throws std::runtime_error naming the directory
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  const std::string& staging() const { return staging_; }
  const std::string& final_dir() const { return final_; }
  std::string staged(const std::string& name) const { return staging_ + "/" + name; }
  void commit();  // throws std::runtime_error naming the file that could not be renamed

 private:
  std::string final_, staging_;
  bool committed_ = false;
};

// links.csv: time_s,ego_station_id,neighbour_station_id, one row per photodiode sample time and
// (receiver, transmitter) pair with at least one visible LED -> photodiode link. The bridge
// makes a sample for every link whose LED a receiver can decode, so the samples are the
// visible links.
class LinksCsvSink final : public sim_bridge::BridgeSink {
 public:
  explicit LinksCsvSink(const std::string& path);  // throws std::runtime_error naming the file
  void on_photodiode_sample(const sim_bridge::PhotodiodeSample& s) override;
  void finish();  // flushes and closes; throws std::runtime_error naming the file on a write error
  std::uint64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::ofstream out_;
  double time_s_ = -1.0;
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs_at_time_;
  std::uint64_t rows_ = 0;
};

// The columns of `v2vlp record`, plus the covariance when the method gives one, the Cramer-Rao
// bound and whether the chosen candidate is the true one when the demo knows them (optional
// columns of the evaluation's poses.csv; empty fields otherwise).
extern const char* const kPosesCsvHeader;

// Adds rows computed after a run (the evaluation's gnss_diff baseline) to the end of its
// poses.csv, in kPosesCsvHeader's columns, so that the file holds every method side by side.
// Written to a copy that replaces the file: an interruption leaves the file as it was. Throws
// std::runtime_error naming the file on a read or write error.
void append_pose_rows(const std::string& poses_path, const std::vector<evaluation::PoseRow>& rows);

// What only a simulation knows, for the windowed estimator's fits: the Cramer-Rao bound of the
// fit's own window at the true pose (crlb_m: the position standard deviation it allows) and
// whether the chosen candidate is the true one (the minimum whose basin holds the truth: a fit
// started at the truth ends there, within a tenth of the chosen fit's own position sigma).
// Truth from the bridge, fits from the services' threads.
class FitDiagnostics final : public sim_bridge::BridgeSink {
 public:
  struct Entry {
    double crlb_m = 0.0;
    bool candidate_correct = false;
  };
  void on_ground_truth(const sim_bridge::GroundTruth& g) override;
  void on_step_end(double time_s) override;  // every vehicle's truth up to time_s is in
  // For LocalizationServiceOptions::window.on_fit; thread-safe. Published fits only. The bridge
  // emits a step's truth after that step's samples, so a fit may come first: it is copied and
  // diagnosed at that step's end (waiting would stall: the bridge waits for the services).
  void on_fit(const participants::WindowFitReport& r);
  void close();  // the bridge has stopped: diagnoses what is left
  const Entry* find(double time_s, std::uint32_t ego, std::uint32_t neighbour, const std::string& method) const;
  std::uint64_t without_truth() const;  // published fits whose time the truth did not cover

 private:
  // A fit waiting for its truth: copies of everything its problem points to.
  struct Pending {
    double time_s;
    std::uint32_t ego, neighbour;
    std::string method;
    WindowEstimator solver;
    VehicleConfig neighbour_config;
    LocalTrajectory ego_motion, neighbour_motion;
    WindowProblem problem;
    Eigen::Vector2d chosen;
    double chosen_sigma_m;  // the chosen fit's position sigma along its worst axis
    explicit Pending(const participants::WindowFitReport& r);
  };
  struct Fit {  // what a diagnosis needs, borrowed
    double time_s;
    std::uint32_t ego, neighbour;
    const std::string& method;
    const WindowEstimator& solver;
    const WindowProblem& problem;
    Eigen::Vector2d chosen;
    double chosen_sigma_m;
  };
  void diagnose(const Fit& f);
  std::optional<Pose2> truth_at(std::uint32_t station, double t) const;  // mutex held
  using Key = std::tuple<std::uint32_t, std::uint32_t, std::string, long long>;
  static Key key(double time_s, std::uint32_t ego, std::uint32_t neighbour, const std::string& method);
  mutable std::mutex mutex_;
  double truth_until_s_ = -1e300;
  bool closed_ = false;
  std::deque<std::unique_ptr<Pending>> pending_;
  std::map<std::uint32_t, std::deque<std::pair<double, Pose2>>> truth_;
  std::map<Key, Entry> entries_;
  std::uint64_t without_truth_ = 0;
};

// Writes every v2vlp/relative_pose sample the participant receives to a CSV file.
class PoseCsvRecorder {
 public:
  // diagnostics (optional, must outlive finish()): their columns are filled in at finish(), once
  // every fit has been diagnosed.
  PoseCsvRecorder(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& path,
                  const FitDiagnostics* diagnostics = nullptr);
  ~PoseCsvRecorder();
  // Returns once no pose arrived for `idle` (wall clock), or after `limit`. DDS delivers on its
  // own threads: the last poses may arrive after the bridge's last step.
  void drain(std::chrono::milliseconds idle, std::chrono::milliseconds limit);
  void finish();  // ends the subscription, flushes and closes; throws naming the file on error
  std::uint64_t rows() const;

 private:
  struct Row {
    double time_s;
    std::uint32_t ego, neighbour;
    std::string method, text;
  };
  std::string path_;
  const FitDiagnostics* diagnostics_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  std::vector<Row> pending_;  // written at finish(), with the diagnostics
  std::uint64_t rows_ = 0;
  std::chrono::steady_clock::time_point last_;
  std::unique_ptr<participants::RelativePoseSubscription> subscription_;
};

// Writes every v2vlp/absolute_pose sample the participant receives to fixes.csv (fixes_csv.hpp).
class FixCsvRecorder {
 public:
  FixCsvRecorder(eprosima::fastdds::dds::DomainParticipant& participant, const std::string& path);  // throws naming the file
  ~FixCsvRecorder();
  void finish();  // ends the subscription, flushes and closes; throws naming the file on error
  std::uint64_t rows() const;
  void drain(std::chrono::milliseconds idle, std::chrono::milliseconds limit);  // as PoseCsvRecorder's

 private:
  std::string path_;
  mutable std::mutex mutex_;
  std::ofstream out_;
  std::uint64_t rows_ = 0;
  std::chrono::steady_clock::time_point last_;
  std::unique_ptr<participants::AbsolutePoseSubscription> subscription_;
};

// One LocalizationService per vehicle on the network, on one shared participant: created when
// the vehicle appears, destroyed when it disappears. Place it before the DDS sink so that a new
// vehicle's readers exist before its first beacon is published.
class LocalizerPerVehicle final : public sim_bridge::BridgeSink {
 public:
  LocalizerPerVehicle(eprosima::fastdds::dds::DomainParticipant& participant,
                      participants::LocalizationServiceOptions options);
  ~LocalizerPerVehicle() override;
  void on_vehicle_appeared(const sim_bridge::VehicleAppeared& e) override;
  void on_vehicle_disappeared(const sim_bridge::VehicleDisappeared& e) override;
  void clear();  // destroys every service (their counters stay in totals())
  std::size_t active() const { return services_.size(); }
  std::uint64_t created() const { return created_; }
  participants::ServiceStats totals() const;

 private:
  void retire(participants::LocalizationService& service);
  eprosima::fastdds::dds::DomainParticipant& participant_;
  participants::LocalizationServiceOptions options_;
  std::map<std::uint32_t, std::unique_ptr<participants::LocalizationService>> services_;
  participants::ServiceStats retired_;
  std::uint64_t created_ = 0;
};

// Counts what the bridge emits, for the progress line.
class CountingSink final : public sim_bridge::BridgeSink {
 public:
  void on_vehicle_appeared(const sim_bridge::VehicleAppeared&) override { ++vehicles_; }
  void on_vehicle_disappeared(const sim_bridge::VehicleDisappeared&) override { --vehicles_; }
  void on_photodiode_sample(const sim_bridge::PhotodiodeSample&) override { ++samples_; }
  void on_step_end(double time_s) override {
    last_step_s_ = time_s;
    ++steps_;
  }
  long vehicles() const { return vehicles_; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t steps() const { return steps_; }  // whole steps
  double last_step_s() const { return last_step_s_; }  // the time of the last whole step

 private:
  long vehicles_ = 0;
  std::uint64_t samples_ = 0, steps_ = 0;
  double last_step_s_ = 0.0;
};

struct LoopOptions {
  double duration_s = 0.0;  // simulated; stops earlier at the scenario's end or when traffic is over
  double realtime = 0.0;    // > 0: simulated seconds per wall second; 0: as fast as possible
  double progress_interval_s = 1.0;  // wall seconds between progress lines on stderr
  std::string label;        // progress line prefix
  double warmup_s = 0.0;    // simulated seconds before `measured_from` is taken (0: at the start)
};
struct LoopResult {
  double end_time_s = 0.0;
  std::uint64_t steps = 0;
  bool interrupted = false;  // stopped by a signal
  double wall_s = 0.0;
  // At the end of the warm-up (when the run got that far): simulated time, wall seconds since
  // the start, the bridge's counters then. What follows is the steady part of a benchmark run.
  bool warmed_up = false;
  double warmup_end_time_s = 0.0, warmup_wall_s = 0.0;
  sim_bridge::BridgeCounters warmup_counters;
};
// Steps the bridge until the duration, the scenario's end, the end of traffic, or a stop signal.
LoopResult run_bridge_loop(sim_bridge::Bridge& bridge, sim_bridge::TrafficSimulation& traffic,
                           const CountingSink& counts, const LoopOptions& options);

// A DDS domain id for run `index` of this process: derived from the pid, so that concurrent
// demos (and tests) mostly stay apart; in 0..kMaxDomainId.
int demo_domain_id(int index);

// --unaligned-clocks (the default) and --aligned-clocks, and BridgeConfig::unaligned_beacon_clocks
// from them: std::invalid_argument when both are given.
void add_clock_options(boost::program_options::options_description& opts);
bool unaligned_clocks(const boost::program_options::variables_map& vm);

}  // namespace v2vlp::app
