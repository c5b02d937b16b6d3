// Multi-process tests over real Fast DDS: `v2vlp vehicle` replays a log generated from the forward
// model, `v2vlp localizer` processes localize the vehicles, `v2vlp record` writes the poses, and
// the recorded poses are compared with the scenario's truth. One DDS domain per test.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "rotation_scenario.hpp"
#include "test_domain.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

extern char** environ;

namespace {

using namespace v2vlp;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

// tests/dds take domains 100.. of the test range (the in-process participants tests take 0..99).
constexpr int kBinaryOffset = 100;
// The log is noiseless and every heading exact at the beacons (turns start and stop on beacon
// times at constant rates): the solvers give ~1e-9 m; the CSV carries 17 significant digits.
// 1e-6 m leaves room for ill-conditioned pairs and is far below any real sensor's resolution.
constexpr double kPoseTolerance = 1e-6;
constexpr double kHeadingToleranceDeg = 1e-6;
// Replay at twice real time: the 12 s log takes 6 s.
constexpr const char* kRate = "2";
// Discovery takes well under a second; on a loaded 2-core CI machine starting four processes can
// take several, so the vehicle waits up to 30 s for its readers before it gives up.
constexpr const char* kWaitTimeout = "30";
// A process that should exit on its own gets this long before the test fails.
constexpr auto kExitTimeout = 60s;

class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& log_file) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(V2VLP_EXECUTABLE));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, V2VLP_EXECUTABLE, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("posix_spawn failed");
  }
  ~Process() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void signal(int sig) const { ::kill(pid_, sig); }
  // The exit status (128 + signal when killed), or -1 on timeout.
  int wait(std::chrono::steady_clock::duration timeout = kExitTimeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

struct Row {
  double time_s;
  std::uint32_t ego, neighbour;
  Eigen::Vector2d position;
  double relative_heading_deg, range_m;
  std::string method, status;
};

class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = std::to_string(test::test_domain_id(kBinaryOffset));
    RecordProperty("domain", domain_);
    std::cerr << "DDS domain " << domain_ << "\n";
    dir_ = fs::temp_directory_path() /
           ("v2vlp_dds_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "log");
    scenario_ = test::facing_pair();
    test::write_fleet_json(scenario_, (dir_ / "FLEET.json").string());
    test::write_replay_log(scenario_, (dir_ / "log").string());
  }
  void TearDown() override {
    if (HasFailure()) {  // the processes' output, to see why
      for (const auto& f : fs::directory_iterator(dir_))
        if (f.path().extension() == ".txt") {
          std::ifstream in(f.path());
          std::cerr << "---- " << f.path().filename() << "\n" << in.rdbuf() << "\n";
        }
    }
    fs::remove_all(dir_);
  }

  std::unique_ptr<Process> start(const std::string& name, std::vector<std::string> args) {
    args.insert(args.end(), {"--domain", domain_});
    return std::make_unique<Process>(args, dir_ / (name + ".txt"));
  }
  // Ends once no pose came for until_idle_s; before the first one it waits as long as the
  // vehicle waits for its readers (process start-up on a loaded machine).
  std::unique_ptr<Process> recorder(double until_idle_s, const std::string& file = "poses.csv") {
    return start("record_" + fs::path(file).stem().string(),
                 {"record", "--out", (dir_ / file).string(), "--until-idle", std::to_string(until_idle_s),
                  "--first-sample-timeout", kWaitTimeout});
  }
  std::unique_ptr<Process> localizer(int station, const std::string& tag = "") {
    return start("localizer" + std::to_string(station) + tag,
                 {"localizer", "--fleet", (dir_ / "FLEET.json").string(), "--station-id", std::to_string(station)});
  }
  std::unique_ptr<Process> vehicle(int wait_readers, std::vector<std::string> extra = {}, const char* rate = kRate) {
    std::vector<std::string> args = {"vehicle", "--fleet", (dir_ / "FLEET.json").string(), "--replay",
                                     (dir_ / "log").string(), "--rate", rate, "--wait-readers",
                                     std::to_string(wait_readers), "--wait-timeout", kWaitTimeout};
    args.insert(args.end(), extra.begin(), extra.end());
    return start("vehicle", args);
  }

  // The newest log time among the poses recorded so far (the recorder flushes every 20 ms), of
  // `ego` or of any; -infinity before the first. A line still being written is skipped. What
  // the test does next then follows the replay's progress, not a guess of the wall time.
  double newest_pose_time(std::optional<std::uint32_t> ego = std::nullopt, const std::string& file = "poses.csv") const {
    std::ifstream in(dir_ / file);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    double newest = -std::numeric_limits<double>::infinity();
    std::size_t begin = text.find('\n');  // after the header
    while (begin != std::string::npos) {
      const std::size_t end = text.find('\n', begin + 1);
      if (end == std::string::npos) break;  // incomplete line
      const std::string line = text.substr(begin + 1, end - begin - 1);
      char* after = nullptr;
      const double t = std::strtod(line.c_str(), &after);
      const unsigned long e = *after == ',' ? std::strtoul(after + 1, nullptr, 10) : 0;
      if (!ego || e == *ego) newest = std::max(newest, t);
      begin = end;
    }
    return newest;
  }
  bool wait_for_pose_time(double log_time_s, std::optional<std::uint32_t> ego = std::nullopt,
                          const std::string& file = "poses.csv") const {
    return test::wait_until([&] { return newest_pose_time(ego, file) >= log_time_s; },
                            std::chrono::seconds(std::stoi(kWaitTimeout)));
  }

  std::vector<Row> read_poses(const std::string& file = "poses.csv") const {
    std::ifstream in(dir_ / file);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header,
              "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,"
              "status");
    in.seekg(0);
    io::CsvReader csv(in, file);
    std::vector<Row> rows;
    io::CsvRow r;
    while (csv.next(r)) {
      rows.push_back({csv.finite(r, 0), static_cast<std::uint32_t>(csv.integer(r, 1, 0, 1LL << 32)),
                      static_cast<std::uint32_t>(csv.integer(r, 2, 0, 1LL << 32)),
                      {csv.finite(r, 3), csv.finite(r, 4)}, csv.finite(r, 5), csv.finite(r, 6),
                      std::string(csv.text(r, 7)), std::string(csv.text(r, 8))});
    }
    return rows;
  }

  // Every unambiguous pose matches the truth; returns the number checked per (ego, method).
  std::map<std::pair<std::uint32_t, std::string>, int> check_against_truth(const std::vector<Row>& rows) const {
    std::map<std::pair<std::uint32_t, std::string>, int> checked;
    for (const auto& row : rows) {
      // The window estimator's poses carry a covariance the CSV lacks; they are checked against it
      // in participants/tests (service_test): the closed forms' 1e-6 m is not theirs.
      if (row.status != "ok" || row.method == "window" || row.method == "snapshot") continue;
      const auto truth = scenario_.truth(row.ego, row.neighbour, row.time_s);
      EXPECT_NEAR((row.position - truth.position_body).norm(), 0.0, kPoseTolerance)
          << "ego " << row.ego << " t=" << row.time_s << " " << row.method;
      // Clockwise on the wire: minus the counter-clockwise relative yaw.
      EXPECT_NEAR(angle_diff(deg_to_rad(row.relative_heading_deg), -truth.relative_yaw), 0.0,
                  deg_to_rad(kHeadingToleranceDeg));
      EXPECT_NEAR(row.range_m, truth.position_body.norm(), kPoseTolerance);
      ++checked[std::make_pair(row.ego, row.method)];
    }
    return checked;
  }

  std::string domain_;
  fs::path dir_;
  test::Scenario scenario_;
};

TEST_F(PipelineTest, ReplayLocalizersAndRecorderTurnALogIntoCorrectRelativePoses) {
  auto record = recorder(3.0);
  auto loc1 = localizer(1);
  auto loc2 = localizer(2);
  auto replay = vehicle(2);
  ASSERT_EQ(replay->wait(), 0);
  ASSERT_EQ(record->wait(), 0);
  // SIGINT/SIGTERM: clean shutdown, exit status 0.
  loc1->signal(SIGTERM);
  loc2->signal(SIGINT);
  EXPECT_EQ(loc1->wait(), 0);
  EXPECT_EQ(loc2->wait(), 0);

  const auto rows = read_poses();
  const auto checked = check_against_truth(rows);
  // Each vehicle sees its own photodiode turn (rx_rotation) and the other's light turn
  // (tx_rotation): 2 s turns at 50 Hz, less the first 0.3 s until the turn reaches 3 deg.
  constexpr int kMinPerMethod = 40;
  for (std::uint32_t ego : {1u, 2u}) {
    EXPECT_GE(checked.count({ego, "rx_rotation"}) ? checked.at({ego, "rx_rotation"}) : 0, kMinPerMethod) << ego;
    EXPECT_GE(checked.count({ego, "tx_rotation"}) ? checked.at({ego, "tx_rotation"}) : 0, kMinPerMethod) << ego;
  }
}

TEST_F(PipelineTest, ALateJoiningLocalizerLocalizesFromWhatItHearsAfterJoining) {
  auto record = recorder(3.0);
  auto loc1 = localizer(1);
  auto replay = vehicle(1);
  // Vehicle 1's localizer has published a pose of log time 4 s: the replay has passed it.
  ASSERT_TRUE(wait_for_pose_time(4.0, 1u)) << "no pose of log time >= 4 s";
  auto loc2 = localizer(2);
  ASSERT_EQ(replay->wait(), 0);
  ASSERT_EQ(record->wait(), 0);
  loc1->signal(SIGTERM);
  loc2->signal(SIGTERM);
  EXPECT_EQ(loc1->wait(), 0);
  EXPECT_EQ(loc2->wait(), 0);

  const auto rows = read_poses();
  check_against_truth(rows);
  int late = 0;
  for (const auto& r : rows) {
    if (r.ego != 2) continue;
    // It started after the replay had passed log time 4 s: it cannot have heard anything older
    // (best-effort, volatile samples).
    EXPECT_GE(r.time_s, 4.0);
    if (r.status == "ok") ++late;
  }
  // Log 5.5..7.5 s (vehicle 1 turns: tx for 2) and 8..10 s (vehicle 2 turns: rx).
  EXPECT_GE(late, 40);
}

// Issue 5: a localizer killed with SIGKILL and restarted publishes poses again within 1 s of
// log time after its restart, beyond what any localizer needs from its start before its first
// pose (the window's warm-up: the log's first poses come only after ~1.4 s of readings of the
// two standing cars). The replay runs at a quarter of real time: the restart itself (process
// start-up, participant, discovery) took 0.5 s of wall time on an idle machine, up to 1.2 s on a
// loaded one (ctest -j2 beside compilers); at half real time a CI run of ctest -j2 alone saw the
// first pose 1.8 s of log time after the restart, at the bound (0.4 s at a quarter, on an idle
// machine). At real time a machine's load, not the localizer, would decide the test; in log
// time, the requirement's unit, the rule is unchanged.
TEST_F(PipelineTest, AKilledLocalizerResumesPublishingAfterARestart) {
  auto record = recorder(3.0);
  auto loc1 = localizer(1);
  auto loc2 = localizer(2);
  auto replay = vehicle(2, {}, "0.25");
  ASSERT_TRUE(wait_for_pose_time(2.0, 1u)) << "vehicle 1's localizer never published";
  loc1->signal(SIGKILL);
  EXPECT_EQ(loc1->wait(), 128 + SIGKILL);
  // Where the replay is now: vehicle 2's localizer keeps publishing through the kill.
  const double restart_log_time = newest_pose_time(2u);
  auto restarted = localizer(1, "_restarted");
  ASSERT_EQ(replay->wait(), 0);
  ASSERT_EQ(record->wait(), 0);
  restarted->signal(SIGTERM);
  loc2->signal(SIGTERM);
  EXPECT_EQ(restarted->wait(), 0);
  EXPECT_EQ(loc2->wait(), 0);

  const auto rows = read_poses();
  check_against_truth(rows);
  int after_restart = 0;
  double first_after_restart = std::numeric_limits<double>::infinity();
  double first_of_vehicle_2 = std::numeric_limits<double>::infinity();  // its localizer ran from the log's start
  for (const auto& r : rows) {
    if (r.ego == 2) first_of_vehicle_2 = std::min(first_of_vehicle_2, r.time_s);
    if (r.ego != 1 || r.time_s <= restart_log_time) continue;
    first_after_restart = std::min(first_after_restart, r.time_s);
    if (r.time_s > 7.5 && r.status == "ok") ++after_restart;
  }
  const double warm_up = first_of_vehicle_2 - scenario_.beacons().front().time_s;
  std::cerr << "restart at log time " << restart_log_time << ": first pose after " << first_after_restart - restart_log_time
            << " s (from the log's start: " << warm_up << " s)\n";
  EXPECT_LE(first_after_restart - restart_log_time, warm_up + 1.0)
      << "restarted at log time " << restart_log_time << ", first pose at " << first_after_restart
      << "; from the log's start the first pose needs " << warm_up << " s";
  // Log 8..10 s: vehicle 2 turns (tx_rotation for vehicle 1), 10.5..11.5 s: both turn.
  EXPECT_GE(after_restart, 40);
}

// Issue 5: a recorder restarted mid-run loses only the gap. A reference recorder runs throughout;
// the recorder under test is killed with SIGKILL at log time 5 s and started again 2 s of log time
// later, into a new file. Each localizer's poses reach a recorder in the order it published them
// (one RELIABLE writer per localizer), so, per ego:
//  - the killed recorder's file holds a prefix of the reference's rows, in whole rows (it dies
//    with at most its last 20 ms unwritten);
//  - the restarted one's rows are a subsequence of the reference's (TRANSIENT_LOCAL: on matching
//    it gets the writer's recent history, then every pose after);
//  - a pose in neither lies in the gap: older than what the reference had written when the
//    restarted recorder wrote its first row.
// The rows are compared as text: both recorders format the same samples the same way.
TEST_F(PipelineTest, ARecorderKilledMidRunAndRestartedLosesOnlyTheGap) {
  constexpr double kKillAtLogS = 5.0;
  constexpr double kDownLogS = 2.0;
  auto reference = recorder(3.0, "reference.csv");
  auto killed = recorder(3.0, "killed.csv");
  auto loc1 = localizer(1);
  auto loc2 = localizer(2);
  auto replay = vehicle(2, {}, "1");
  ASSERT_TRUE(wait_for_pose_time(kKillAtLogS, std::nullopt, "killed.csv")) << "no pose of log time >= 5 s";
  killed->signal(SIGKILL);
  EXPECT_EQ(killed->wait(), 128 + SIGKILL);
  const double killed_at = newest_pose_time(std::nullopt, "killed.csv");
  ASSERT_TRUE(wait_for_pose_time(killed_at + kDownLogS, std::nullopt, "reference.csv"));
  auto restarted = recorder(3.0, "restarted.csv");
  // Per ego (each localizer's writer is matched on its own): the log time the reference had
  // reached when the restarted recorder's first rows of that ego were on disk.
  std::map<std::uint32_t, double> up_at;
  ASSERT_TRUE(test::wait_until(
      [&] {
        for (std::uint32_t ego : {1u, 2u})
          if (!up_at.count(ego) && std::isfinite(newest_pose_time(ego, "restarted.csv")))
            up_at[ego] = newest_pose_time(ego, "reference.csv");
        return up_at.size() == 2;
      },
      std::chrono::seconds(std::stoi(kWaitTimeout))))
      << "the restarted recorder wrote nothing of ego " << (up_at.count(1) ? 2 : 1);
  ASSERT_EQ(replay->wait(), 0);
  ASSERT_EQ(reference->wait(), 0);
  ASSERT_EQ(restarted->wait(), 0);
  loc1->signal(SIGTERM);
  loc2->signal(SIGTERM);
  EXPECT_EQ(loc1->wait(), 0);
  EXPECT_EQ(loc2->wait(), 0);

  // Every file is whole rows that parse (read_poses fails on a malformed one); the rows by ego.
  const auto rows_by_ego = [&](const std::string& file) {
    std::ifstream in(dir_ / file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(!text.empty() && text.back() == '\n') << file << " ends in half a row";
    read_poses(file);
    std::map<std::uint32_t, std::vector<std::string>> by_ego;
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) by_ego[static_cast<std::uint32_t>(std::stoul(line.substr(line.find(',') + 1)))].push_back(line);
    return by_ego;
  };
  const auto ref = rows_by_ego("reference.csv");
  auto before = rows_by_ego("killed.csv");
  auto after = rows_by_ego("restarted.csv");
  ASSERT_EQ(ref.size(), 2u) << "both localizers published";
  int lost = 0, total = 0;
  double gap_begin = std::numeric_limits<double>::infinity(), gap_end = -gap_begin;
  for (const auto& [ego, rows] : ref) {
    const auto& b = before[ego];
    const auto& a = after[ego];
    ASSERT_LE(b.size(), rows.size()) << "ego " << ego;
    for (std::size_t i = 0; i < b.size(); ++i)
      ASSERT_EQ(b[i], rows[i]) << "ego " << ego << ": the killed recorder's row " << i << " is not the reference's";
    // Walk the reference after the prefix; the restarted file's rows must come in the same order.
    std::size_t j = 0;
    for (std::size_t i = b.size(); i < rows.size(); ++i) {
      if (j < a.size() && a[j] == rows[i]) {
        ++j;
        continue;
      }
      const double t = std::stod(rows[i]);
      EXPECT_LT(t, up_at[ego]) << "ego " << ego << ": lost a pose of log time " << t << ", after the restarted recorder was up";
      gap_begin = std::min(gap_begin, t);
      gap_end = std::max(gap_end, t);
      ++lost;
    }
    EXPECT_EQ(j, a.size()) << "ego " << ego << ": the restarted recorder has rows the reference has not, or out of order";
    total += static_cast<int>(rows.size());
    // The restarted recorder recorded the rest of the log: vehicle 2 turns at 8..10 s, both at 10.5..11.5 s.
    const double up = up_at[ego];
    EXPECT_GE(std::count_if(a.begin(), a.end(), [up](const std::string& r) { return std::stod(r) > up; }), 40)
        << "ego " << ego;
  }
  std::cerr << total << " poses; killed at log time " << killed_at << ", restarted one up at " << up_at[1] << " / "
            << up_at[2] << " (ego 1 / 2); "
            << lost << " lost";
  if (lost > 0) std::cerr << ", of log times " << gap_begin << " .. " << gap_end;
  std::cerr << "\n";
}

// Issue 5: 30 % random loss of beacons and photodiode samples (independently, on the way to
// DDS) still gives poses most of the time, with bounded error: the same log is replayed without
// and then with the loss.
TEST_F(PipelineTest, ThirtyPercentLossOfBeaconsAndSamplesStillGivesPosesMostOfTheTime) {
  const auto run = [&](std::vector<std::string> vehicle_args) {
    auto record = recorder(3.0);
    auto loc1 = localizer(1);
    auto loc2 = localizer(2);
    auto replay = vehicle(2, vehicle_args);
    EXPECT_EQ(replay->wait(), 0);
    EXPECT_EQ(record->wait(), 0);
    loc1->signal(SIGTERM);
    loc2->signal(SIGTERM);
    EXPECT_EQ(loc1->wait(), 0);
    EXPECT_EQ(loc2->wait(), 0);
    return read_poses();  // the next recorder starts poses.csv afresh
  };
  // The link is visible throughout the log; from 2 s on (after the window's warm-up, 0.8 s
  // without loss) each 0.1 s of log time should hold a pose of each vehicle.
  constexpr double kFrom = 2.0, kBin = 0.1;
  const double to = scenario_.beacons().back().time_s;
  const auto bins = static_cast<int>(std::floor((to - kFrom) / kBin));
  struct Outcome {
    double coverage = 0.0, median_window_error_m = 0.0;
  };
  const auto outcome = [&](const std::vector<Row>& rows, std::uint32_t ego) {
    std::set<int> covered;
    std::vector<double> errors;
    for (const auto& r : rows) {
      if (r.ego != ego || r.status != "ok" || r.time_s < kFrom) continue;
      covered.insert(static_cast<int>(std::floor((r.time_s - kFrom) / kBin)));
      if (r.method == "window")
        errors.push_back((r.position - scenario_.truth(r.ego, r.neighbour, r.time_s).position_body).norm());
    }
    Outcome o;
    o.coverage = static_cast<double>(covered.size()) / bins;
    std::sort(errors.begin(), errors.end());
    o.median_window_error_m = errors.empty() ? std::numeric_limits<double>::infinity() : errors[errors.size() / 2];
    return o;
  };
  const auto full = run({});
  const auto lossy = run({"--drop", "0.3"});
  for (std::uint32_t ego : {1u, 2u}) {
    const Outcome a = outcome(full, ego), b = outcome(lossy, ego);
    std::cerr << "ego " << ego << ": coverage " << a.coverage << " -> " << b.coverage << ", window median error "
              << a.median_window_error_m << " -> " << b.median_window_error_m << " m\n";
    EXPECT_GE(b.coverage, 0.8) << ego;
    // Bounded: the beacons' odometer keeps the odometry whole across lost beacons (without it the
    // median was 20 cm here); what the loss adds is fewer readings and headings interpolated over
    // twice the beacon period at the turns' ends: measured +0.4 to +0.8 cm, bounded at +2 cm.
    EXPECT_LE(b.median_window_error_m, a.median_window_error_m + 0.02) << ego;
  }
}

// A copy of the shipped profiles file with the beacon writer made RELIABLE.
std::string reliable_beacon_profiles() {
  std::ifstream in(V2VLP_TEST_PROFILES);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const auto writer = xml.find("profile_name=\"v2vlp_beacon_writer\"");
  const std::string best_effort = "<reliability><kind>BEST_EFFORT</kind></reliability>";
  const auto at = xml.find(best_effort, writer);
  if (writer == std::string::npos || at == std::string::npos) return {};
  return xml.replace(at, best_effort.size(), "<reliability><kind>RELIABLE</kind></reliability>");
}

TEST_F(PipelineTest, TheVehicleFollowsTheXmlProfileAReliableReaderOfBestEffortBeaconsReceivesNothing) {
  // This process: the shipped profiles plus one test reader profile that asks for RELIABLE beacons.
  participants::load_profiles(std::string(V2VLP_TEST_PROFILES));
  const fs::path reader_xml = dir_ / "reader.xml";
  std::ofstream(reader_xml) << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_reader profile_name="test_reliable_beacon_reader">
    <qos><reliability><kind>RELIABLE</kind></reliability></qos>
  </data_reader>
</profiles></dds>)";
  ASSERT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(reader_xml.string()),
            ReturnCode_t::RETCODE_OK);
  const std::string xml = reliable_beacon_profiles();
  ASSERT_FALSE(xml.empty());
  const fs::path relaxed = dir_ / "reliable_beacons.xml";
  std::ofstream(relaxed) << xml;
  scenario_.duration_s = 3.0;
  test::write_replay_log(scenario_, (dir_ / "log").string());

  participants::OwnedParticipant p(std::stoi(domain_));
  participants::BeaconSubscription best_effort(p.get(), {});
  participants::PhotodiodeSubscription samples(p.get(), {});
  {
    participants::BeaconSubscription reliable(p.get(), {}, "test_reliable_beacon_reader");
    auto replay = vehicle(1);  // shipped profiles: BEST_EFFORT beacons
    ASSERT_EQ(replay->wait(), 0);
    EXPECT_GT(best_effort.received(), 0u);
    EXPECT_EQ(reliable.received(), 0u);
    EXPECT_GT(reliable.incompatible_qos_events(), 0);
  }
  {
    participants::BeaconSubscription reliable(p.get(), {}, "test_reliable_beacon_reader");
    auto replay = vehicle(1, {"--profiles", relaxed.string()});  // RELIABLE beacons: now they match
    ASSERT_EQ(replay->wait(), 0);
    EXPECT_GT(reliable.received(), 0u);
    EXPECT_EQ(reliable.incompatible_qos_events(), 0);
  }
}

// DDS-Security on the command line: every command with `--security DIR --identity NAME` (the
// recorder with a subscribe-only identity), the PKI made at test time by make_security.sh. A
// recorder without --security on the same domain records nothing.
TEST_F(PipelineTest, SecuredCommandsTurnALogIntoCorrectPosesThatAPlainRecorderNeverSees) {
  const std::string pki = (dir_ / "pki").string();
  const std::string make = std::string("bash '") + V2VLP_TEST_MAKE_SECURITY + "' '" + pki +
                           "' --vehicles 2 replay --subscribe-only monitor --subscribe-only probe >'" + (dir_ / "pki.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0);
  scenario_.duration_s = 3.0;  // vehicle 1 turns over [0.5, 2.5] s
  test::write_replay_log(scenario_, (dir_ / "log").string());
  auto as = [&](std::vector<std::string> args, const char* identity) {
    args.insert(args.end(), {"--security", pki, "--identity", identity});
    return args;
  };
  const std::string fleet = (dir_ / "FLEET.json").string();
  auto plain = start("record_plain", {"record", "--out", (dir_ / "plain.csv").string()});
  auto record = start("record", as({"record", "--out", (dir_ / "poses.csv").string(), "--until-idle", "3",
                                    "--first-sample-timeout", kWaitTimeout}, "monitor"));
  // Secured discovery is a handshake per pair of processes. With all five started at once, about
  // one run in fifteen here had one pair (the recorder and a localizer) never match, while both
  // matched everyone else: Fast DDS 2.9 (a race of this kind, a participant authenticating
  // several at once, was fixed later: eProsima/Fast-DDS PR 4188). So the localizers start one at
  // a time, each once this process's own secured reader has matched the previous one's writer.
  participants::load_profiles(std::string(V2VLP_TEST_PROFILES));
  participants::OwnedParticipant probe(std::stoi(domain_), participants::profile::participant_secure,
                                       participants::SecurityFiles::from_directory(pki, "probe"));
  participants::RelativePoseSubscription probe_poses(probe.get(), {});
  const auto wait_timeout = std::chrono::seconds(std::stoi(kWaitTimeout));
  auto loc1 = start("localizer1", as({"localizer", "--fleet", fleet, "--station-id", "1"}, "vehicle1"));
  ASSERT_TRUE(test::wait_until([&] { return probe_poses.matched_writers() == 1; }, wait_timeout));
  auto loc2 = start("localizer2", as({"localizer", "--fleet", fleet, "--station-id", "2"}, "vehicle2"));
  ASSERT_TRUE(test::wait_until([&] { return probe_poses.matched_writers() == 2; }, wait_timeout));
  auto replay = start("vehicle", as({"vehicle", "--fleet", fleet, "--replay", (dir_ / "log").string(), "--rate", kRate,
                                     "--wait-readers", "2", "--wait-timeout", kWaitTimeout}, "replay"));
  ASSERT_EQ(replay->wait(), 0);
  ASSERT_EQ(record->wait(), 0);
  for (const auto* p : {&loc1, &loc2, &plain}) {
    (*p)->signal(SIGTERM);
    EXPECT_EQ((*p)->wait(), 0);
  }
  const auto checked = check_against_truth(read_poses());
  constexpr int kMinPerMethod = 40;  // a 2 s turn at 50 Hz, less the first 0.3 s
  EXPECT_GE(checked.count({1u, "rx_rotation"}) ? checked.at({1u, "rx_rotation"}) : 0, kMinPerMethod);
  EXPECT_GE(checked.count({2u, "tx_rotation"}) ? checked.at({2u, "tx_rotation"}) : 0, kMinPerMethod);
  std::ifstream in(dir_ / "plain.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_FALSE(std::getline(in, row)) << "the plain recorder got a pose: " << row;
}

TEST_F(PipelineTest, SecuredCommandsNameAMissingIdentityOrSecurityFileAndExit) {
  const std::string pki = (dir_ / "pki").string();
  const std::string fleet = (dir_ / "FLEET.json").string();
  auto no_identity = start("no_identity", {"localizer", "--fleet", fleet, "--station-id", "1", "--security", pki});
  EXPECT_EQ(no_identity->wait(), 2);
  auto no_files = start("no_files", {"record", "--out", (dir_ / "x.csv").string(), "--security", pki, "--identity", "nobody"});
  EXPECT_EQ(no_files->wait(), 2);
  auto output = [&](const char* name) {
    std::ifstream in(dir_ / (std::string(name) + ".txt"));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  EXPECT_NE(output("no_identity").find("--security needs --identity NAME"), std::string::npos) << output("no_identity");
  EXPECT_NE(output("no_files").find(pki + "/ca_cert.pem does not exist"), std::string::npos) << output("no_files");
}

}  // namespace
