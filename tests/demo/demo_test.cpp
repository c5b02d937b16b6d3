// `v2vlp demo` and `v2vlp bridge` as a user runs them, with real SUMO and real Fast DDS:
//  - 10 s of `highway` through libsumo -> DDS -> one localizer per vehicle -> the recorder ->
//    the evaluation: poses appear, and the report's figures are those recomputed here from the
//    run's own poses.csv and truth.csv;
//  - the gnss_diff baseline from the run's gnss.csv is in the report and in poses.csv, and
//    evaluating those files again gives the same;
//  - the bridge through libtraci against a `sumo` server this test starts on a free port;
//  - that server killed mid-run: the bridge names the failure, exits with status 3 and leaves
//    complete files up to its last whole step;
//  - bad input (a missing scenario, no server) fails with exit status 2 and writes nothing.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/inputs.hpp"
#include "v2vlp/evaluation/truth.hpp"

namespace v2vlp::cli_test {
namespace {

namespace fs = std::filesystem;
namespace ev = v2vlp::evaluation;

// report.json carries doubles at round-trip precision; the recomputation below sums and sorts
// in another order, so the figures agree to rounding: 1e-9 relative is ~1e6 ulps of slack.
constexpr double kRelTol = 1e-9;
// Simulated seconds of the demo run: the brief's 10 s of highway (vehicles depart from 0 s and
// localizers answer within the first second, so 10 s gives thousands of poses).
constexpr double kDemoSeconds = 10.0;
// The libtraci bridge run: 5 s, i.e. 100 SUMO steps of 0.05 s.
constexpr double kTraciSeconds = 5.0;
constexpr double kStepS = 0.05;
// The server needs a moment to open its port; the bridge retries once per second.
constexpr int kConnectRetries = 20;

struct ScratchDir {
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "v2vlp-demo-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string path;
};

double quantile_linear(std::vector<double> v, double p) {  // numpy's default "linear"
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - std::floor(h)) * (v[hi] - v[lo]);
}

void expect_close(double report, double recomputed, const std::string& what) {
  EXPECT_NEAR(report, recomputed, kRelTol * std::max(1.0, std::abs(recomputed))) << what;
}

// The demo runs once for the suite (about half a minute); the tests read its files.
class DemoCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    result_ = new RunResult(run_cli({"demo", "--scenario", "highway", "--fleet", "single", "--duration",
                                     std::to_string(kDemoSeconds), "--out", dir_->path}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete dir_;
  }
  static std::string run_dir() { return dir_->path + "/highway/single"; }
  static ScratchDir* dir_;
  static RunResult* result_;
};
ScratchDir* DemoCommand::dir_ = nullptr;
RunResult* DemoCommand::result_ = nullptr;

TEST_F(DemoCommand, FinishesAndWritesTheReportTheRunFilesAndThePlots) {
  ASSERT_EQ(result_->exit_status, 0) << result_->err;
  for (const char* f : {"report.json", "report.md"}) EXPECT_TRUE(fs::is_regular_file(dir_->path + "/" + f)) << f;
  for (const char* f : {"poses.csv", "truth.csv", "links.csv", "gnss.csv", "stations.csv", "fleet.json"})
    EXPECT_TRUE(fs::is_regular_file(run_dir() + "/" + f)) << f;
  // Nothing left under a staging name.
  for (const auto& e : fs::directory_iterator(run_dir()))
    EXPECT_EQ(e.path().filename().string().rfind(".partial", 0), std::string::npos) << e.path();
  EXPECT_NE(result_->out.find("| method |"), std::string::npos) << "the report table is printed";
  EXPECT_NE(result_->out.find("report: " + dir_->path + "/report.json"), std::string::npos);
}

TEST_F(DemoCommand, RecordsPosesFromTheLocalizersWithTheTruthOfEveryVehicle) {
  ASSERT_EQ(result_->exit_status, 0) << result_->err;
  const auto poses = ev::read_poses_file(run_dir() + "/poses.csv");
  const auto truth = ev::read_truth_file(run_dir() + "/truth.csv");
  const auto links = ev::read_links_file(run_dir() + "/links.csv");
  EXPECT_TRUE(poses.errors.empty()) << poses.errors.front();
  EXPECT_TRUE(truth.errors.empty());
  EXPECT_TRUE(links.errors.empty());
  ASSERT_FALSE(poses.rows.empty()) << "no relative pose reached the recorder";
  ASSERT_FALSE(links.rows.empty());
  // Truth covers the run: the last truth row is at the run's end.
  double last_truth = 0.0;
  for (const auto& t : truth.rows) last_truth = std::max(last_truth, t.time_s);
  EXPECT_NEAR(last_truth, kDemoSeconds, kStepS / 2);
  // Every pose is between two vehicles that have truth.
  const ev::TruthTrajectories tracks(truth.rows);
  for (const auto& p : poses.rows) {
    ASSERT_NE(p.ego, p.neighbour);
    ASSERT_LE(p.time_s, kDemoSeconds + kStepS);
  }
  EXPECT_GE(tracks.stations(), 2u);
}

TEST_F(DemoCommand, ReportFiguresEqualThoseRecomputedFromPosesAndTruth) {
  ASSERT_EQ(result_->exit_status, 0) << result_->err;
  const auto report = nlohmann::json::parse(slurp(dir_->path + "/report.json"));
  const auto& methods = report.at("scenarios").at("highway").at("single").at("methods");
  ASSERT_TRUE(methods.is_object());
  ASSERT_FALSE(methods.empty());

  // Recompute: error = |estimate - truth of the neighbour centre in the ego body frame|, with
  // both vehicles' truth interpolated at the pose's time (the documented definition).
  const auto poses = ev::read_poses_file(run_dir() + "/poses.csv");
  const ev::TruthTrajectories tracks(ev::read_truth_file(run_dir() + "/truth.csv").rows);
  std::map<std::string, std::vector<double>> errors;
  for (const auto& p : poses.rows) {
    if (!p.has_position) continue;
    const auto ego = tracks.at(p.ego, p.time_s), nb = tracks.at(p.neighbour, p.time_s);
    if (ego.status != ev::TruthTrajectories::Status::ok || nb.status != ev::TruthTrajectories::Status::ok) continue;
    const Eigen::Vector2d truth_body = ego.pose.to_body(nb.pose.position);
    errors[p.method].push_back((Eigen::Vector2d(p.x_forward_m, p.y_left_m) - truth_body).norm());
  }
  ASSERT_FALSE(errors.empty());
  for (const auto& [method, e] : errors) {
    SCOPED_TRACE(method);
    ASSERT_TRUE(methods.contains(method));
    const auto& m = methods.at(method);
    ASSERT_EQ(m.at("count").get<std::size_t>(), e.size());
    double sum_sq = 0.0;
    for (double x : e) sum_sq += x * x;
    expect_close(m.at("median_m").get<double>(), quantile_linear(e, 0.5), "median_m");
    expect_close(m.at("p95_m").get<double>(), quantile_linear(e, 0.95), "p95_m");
    expect_close(m.at("rmse_m").get<double>(), std::sqrt(sum_sq / static_cast<double>(e.size())), "rmse_m");
  }
}

// gnss_diff: each vehicle's GNSS error is N(0, 1.5 m) per axis, independent between vehicles,
// so the difference of two is N(0, sqrt(2) 1.5 m = 2.12 m) per axis and its length is Rayleigh
// distributed with median 2.12 sqrt(2 ln 2) = 2.50 m. With a 10 s correlation time a 10 s run
// holds only about one independent draw per vehicle pair, so the run's median is that of a few
// dozen Rayleigh draws at best. The band is the Rayleigh 10.5 % and 93.8 % quantiles (1.0 m and
// 5.0 m): the median of even five independent pairs leaves it with probability ~1 %, while the
// mistakes it is there for do not stay inside (no noise: ~0 m; a wrong heading: errors of the
// 5-50 m ranges; a sigma applied as a variance or twice: medians of 3.8 m and up, caught by the
// unit tests' tighter checks of the model, not by this band).
constexpr double kGnssDiffMedianLowM = 1.0;
constexpr double kGnssDiffMedianHighM = 5.0;

TEST_F(DemoCommand, ReportsTheGnssDiffBaselineWithTheErrorOfTwoVehiclesGnss) {
  ASSERT_EQ(result_->exit_status, 0) << result_->err;
  const auto gnss = ev::read_gnss_file(run_dir() + "/gnss.csv");
  EXPECT_TRUE(gnss.errors.empty()) << gnss.errors.front();
  ASSERT_FALSE(gnss.rows.empty());
  const auto report = nlohmann::json::parse(slurp(dir_->path + "/report.json"));
  const auto& run = report.at("scenarios").at("highway").at("single");
  ASSERT_TRUE(run.at("methods").contains("gnss_diff")) << "the demo passes gnss.csv to the evaluation";
  const auto& g = run.at("methods").at("gnss_diff");
  EXPECT_GT(g.at("count").get<std::size_t>(), 0u);
  const double median = g.at("median_m").get<double>();
  EXPECT_GE(median, kGnssDiffMedianLowM);
  EXPECT_LE(median, kGnssDiffMedianHighM);
  // One fix per vehicle and beacon (20 Hz), each vehicle's beacons at a phase of its own: a link
  // instant lacks a fix only before a vehicle's first beacon (up to one period after it entered)
  // or after its last. So the instants without a fix are at most the link instants outside
  // either vehicle's span of fixes, and those are few.
  std::map<std::uint32_t, std::pair<double, double>> span;
  for (const auto& f : gnss.rows) {
    auto& [first, last] = span.try_emplace(f.station, f.time_s, f.time_s).first->second;
    first = std::min(first, f.time_s);
    last = std::max(last, f.time_s);
  }
  const auto links = ev::read_links_file(run_dir() + "/links.csv");
  std::size_t outside = 0;
  for (const auto& l : links.rows)
    for (std::uint32_t st : {l.ego, l.neighbour}) {
      const auto it = span.find(st);
      if (it == span.end() || l.time_s < it->second.first || l.time_s > it->second.second) {
        ++outside;
        break;
      }
    }
  const auto without_fix = run.at("inputs").at("gnss_diff_without_fix").get<std::size_t>();
  EXPECT_LE(without_fix, outside);
  EXPECT_LT(outside, links.rows.size() / 20) << "more than one link instant in twenty outside the fixes";
  EXPECT_NE(result_->out.find("| gnss_diff |"), std::string::npos) << "in the printed table";

  // poses.csv holds the baseline's outputs beside the localizers' (the report's figures from
  // them: ReportFiguresEqualThoseRecomputedFromPosesAndTruth), ...
  const auto poses = ev::read_poses_file(run_dir() + "/poses.csv");
  const auto count = static_cast<std::size_t>(
      std::count_if(poses.rows.begin(), poses.rows.end(), [](const ev::PoseRow& p) { return p.method == "gnss_diff"; }));
  EXPECT_EQ(count, g.at("count").get<std::size_t>());
  EXPECT_EQ(run.at("inputs").at("gnss_diff_recorded_replaced").get<std::size_t>(), 0u) << "the recorder writes none";
  // ... and evaluating the run's files again, gnss.csv included, replaces them by the same.
  ev::RunFiles files;
  files.scenario = "highway";
  files.fleet = "single";
  files.poses_path = run_dir() + "/poses.csv";
  files.truth_path = run_dir() + "/truth.csv";
  files.links_path = run_dir() + "/links.csv";
  files.gnss_path = run_dir() + "/gnss.csv";
  const ev::RunResult again = ev::evaluate_run(ev::load_run(files), ev::Options{});
  EXPECT_EQ(again.gnss_diff_recorded_replaced, count);
  const auto it = std::find_if(again.methods.begin(), again.methods.end(),
                               [](const ev::MethodResult& m) { return m.method == "gnss_diff"; });
  ASSERT_NE(it, again.methods.end());
  EXPECT_EQ(it->all.errors.count, count);
  ASSERT_TRUE(it->all.errors.median_m.has_value());
  expect_close(*it->all.errors.median_m, median, "gnss_diff median_m evaluated again");
}

// --- the bridge through libtraci ---

int free_tcp_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("no free port");
  }
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

// A `sumo --remote-port P` server for the scope; killed if it did not end by itself.
class SumoServer {
 public:
  SumoServer(const std::string& sumocfg, int port) {
    ::setenv("SUMO_HOME", V2VLP_SUMO_HOME, 0);  // SUMO's XML schemas, without which it warns
    std::vector<std::string> storage{V2VLP_SUMO_BINARY, "-c", sumocfg, "--remote-port", std::to_string(port),
                                     "--no-step-log", "true"};
    std::vector<char*> argv;
    for (auto& s : storage) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    if (posix_spawn(&pid_, storage[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~SumoServer() {
    if (pid_ <= 0) return;
    // The server ends when its only client closes the connection; give it a moment.
    for (int i = 0; i < 50; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }
  // SIGKILL: the server dies at once, without closing its TraCI connection.
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

// `v2vlp args...` as a child process that runs while the test acts (stdout and stderr to files
// of `dir`); killed at the end of the scope if it still runs.
class RunningCli {
 public:
  RunningCli(const std::vector<std::string>& args, const std::string& dir)
      : out_(dir + "/cli.stdout"), err_(dir + "/cli.stderr") {
    std::vector<std::string> storage{cli_path()};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (posix_spawn(&pid_, storage[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~RunningCli() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  bool started() const { return pid_ > 0; }
  std::string err() const { return slurp(err_); }
  // The wait status once the process has ended, or nullopt when it still runs after `limit`.
  std::optional<int> wait_for(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    for (;;) {
      int status = 0;
      if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      if (std::chrono::steady_clock::now() > end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

 private:
  std::string out_, err_;
  pid_t pid_ = -1;
};

template <class F>
bool wait_until(F done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST(BridgeCommand, ThroughLibtraciToASumoServerWritesTheReplayFiles) {
  ScratchDir dir;
  const int port = free_tcp_port();
  SumoServer server(std::string(V2VLP_SCENARIOS_DIR) + "/highway/highway.sumocfg", port);
  ASSERT_TRUE(server.started());
  const std::string out = dir.path + "/replay";
  const auto r = run_cli({"bridge", "--traci", "127.0.0.1:" + std::to_string(port), "--connect-retries",
                          std::to_string(kConnectRetries), "--csv-out", out, "--duration",
                          std::to_string(kTraciSeconds), "--no-dds"});
  ASSERT_EQ(r.exit_status, 0) << r.err;

  const auto truth = parse_table(slurp(out + "/truth.csv"));
  EXPECT_EQ(truth.header, (std::vector<std::string>{"time_s", "station_id", "east_m", "north_m", "heading_deg"}));
  ASSERT_FALSE(truth.rows.empty());
  double last = 0.0;
  for (std::size_t i = 0; i < truth.rows.size(); ++i) {
    last = std::max(last, truth.number(i, "time_s"));
    const double h = truth.number(i, "heading_deg");
    EXPECT_TRUE(h >= 0.0 && h < 360.0) << h;
  }
  EXPECT_NEAR(last, kTraciSeconds, kStepS / 2) << "the run stops at --duration";

  const auto beacons = parse_table(slurp(out + "/beacons.csv"));
  EXPECT_EQ(beacons.header,
            (std::vector<std::string>{"time_s", "station_id", "heading_deg", "disp_forward_m", "disp_left_m",
                                      "heading_std_deg", "disp_std_m"}));
  EXPECT_FALSE(beacons.rows.empty());
  const auto samples = parse_table(slurp(out + "/photodiode.csv"));
  EXPECT_FALSE(samples.rows.empty()) << "platoons on the highway see each other's lights";
  // Every link instant is a (time, rx, tx) of a photodiode sample and vice versa.
  const auto links = parse_table(slurp(out + "/links.csv"));
  EXPECT_EQ(links.header, (std::vector<std::string>{"time_s", "ego_station_id", "neighbour_station_id"}));
  // Times compared in microseconds: photodiode.csv prints them with six decimals.
  const auto us = [](double t) { return std::llround(t * 1e6); };
  std::set<std::tuple<long long, std::string, std::string>> from_samples, from_links;
  for (std::size_t i = 0; i < samples.rows.size(); ++i)
    from_samples.insert({us(samples.number(i, "time_s")), samples.at(i, "rx_station_id"), samples.at(i, "tx_station_id")});
  for (std::size_t i = 0; i < links.rows.size(); ++i)
    from_links.insert({us(links.number(i, "time_s")), links.at(i, "ego_station_id"), links.at(i, "neighbour_station_id")});
  EXPECT_EQ(from_links.size(), links.rows.size()) << "one row per time and pair";
  EXPECT_EQ(from_links, from_samples);
  EXPECT_TRUE(fs::is_regular_file(out + "/stations.csv"));
  EXPECT_TRUE(fs::is_regular_file(out + "/fleet.json"));
}

// The server killed mid-run. These bound failures only (a hang, a server that never starts):
// the bridge reports progress once per wall second, and notices a dead server at its next call.
constexpr auto kProgressTimeout = std::chrono::milliseconds(60000);
constexpr auto kExitTimeout = std::chrono::milliseconds(30000);
// Paced at 10 simulated seconds per wall second: the 60 s scenario lasts 6 s, the first progress
// line (after one wall second) comes near t = 10 s, well inside it.
constexpr double kKillRealtime = 10.0;
constexpr int kExitSumoFailed = 3;

TEST(BridgeCommand, ASumoServerKilledMidRunEndsTheBridgeWithAnErrorAndCompleteFiles) {
  ScratchDir dir;
  const int port = free_tcp_port();
  SumoServer server(std::string(V2VLP_SCENARIOS_DIR) + "/highway/highway.sumocfg", port);
  ASSERT_TRUE(server.started());
  const std::string where = "127.0.0.1:" + std::to_string(port);
  const std::string out = dir.path + "/replay";
  RunningCli bridge({"bridge", "--traci", where, "--connect-retries", std::to_string(kConnectRetries), "--csv-out",
                     out, "--no-dds", "--realtime", std::to_string(kKillRealtime)},
                    dir.path);
  ASSERT_TRUE(bridge.started());
  ASSERT_TRUE(wait_until([&] { return bridge.err().find(" s simulated") != std::string::npos; }, kProgressTimeout))
      << bridge.err();
  server.kill_now();
  const auto status = bridge.wait_for(kExitTimeout);
  ASSERT_TRUE(status.has_value()) << "the bridge still runs after its server died:\n" << bridge.err();
  const std::string err = bridge.err();
  ASSERT_TRUE(WIFEXITED(*status)) << "ended by signal " << WTERMSIG(*status) << " (a crash or an abort):\n" << err;
  EXPECT_EQ(WEXITSTATUS(*status), kExitSumoFailed) << err;
  // A clear error naming what failed, where and when; then what was written.
  EXPECT_NE(err.find("error: libtraci: lost the connection to the SUMO server at " + where), std::string::npos) << err;
  EXPECT_NE(err.find("at simulation time "), std::string::npos) << err;
  const std::string stopped = "stopped by the SUMO failure at t = ";
  const auto at = err.find(stopped);
  ASSERT_NE(at, std::string::npos) << err;
  const double failed_at = std::stod(err.substr(at + stopped.size()));
  EXPECT_NE(err.find("complete up to the failure"), std::string::npos) << err;
  EXPECT_GT(failed_at, 0.0);
  EXPECT_LT(failed_at, 60.0) << "killed mid-run, before the scenario's end";

  // Every file in place (nothing left under a staging name), each with its header and only
  // whole rows: as many fields as the header, the last line ended.
  ASSERT_TRUE(fs::is_directory(out)) << err;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().rfind(".partial", 0), std::string::npos) << e.path();
  const std::map<std::string, std::vector<std::string>> headers = {
      {"beacons.csv", {"time_s", "station_id", "heading_deg", "disp_forward_m", "disp_left_m", "heading_std_deg",
                       "disp_std_m"}},
      {"photodiode.csv", {"time_s", "rx_station_id", "detector_id", "tx_station_id", "led_id", "rss_w"}},
      {"truth.csv", {"time_s", "station_id", "east_m", "north_m", "heading_deg"}},
      {"gnss.csv", {"time_s", "station_id", "east_m", "north_m"}},
      {"links.csv", {"time_s", "ego_station_id", "neighbour_station_id"}},
      {"stations.csv", {"station_id", "sumo_id", "vehicle_type", "vehicle_class", "appeared_s", "disappeared_s"}}};
  std::map<std::string, Table> tables;
  for (const auto& [name, header] : headers) {
    SCOPED_TRACE(name);
    const std::string text = slurp(out + "/" + name);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n') << "the last row is cut";
    const Table t = parse_table(text);
    EXPECT_EQ(t.header, header);
    for (std::size_t i = 0; i < t.rows.size(); ++i) ASSERT_EQ(t.rows[i].size(), header.size()) << "row " << i;
    tables[name] = t;
  }
  EXPECT_TRUE(fs::is_regular_file(out + "/fleet.json"));
  const Table& truth = tables["truth.csv"];
  ASSERT_FALSE(truth.rows.empty());
  ASSERT_FALSE(tables["photodiode.csv"].rows.empty());
  // The files end with the last whole step: truth up to the failure time, and at that time one
  // row for each vehicle on the network then (stations.csv: appeared, not yet gone).
  double last = 0.0;
  for (std::size_t i = 0; i < truth.rows.size(); ++i) last = std::max(last, truth.number(i, "time_s"));
  EXPECT_NEAR(last, failed_at, kStepS / 2);
  std::size_t at_last = 0;
  for (std::size_t i = 0; i < truth.rows.size(); ++i) at_last += std::abs(truth.number(i, "time_s") - last) < kStepS / 2;
  const Table& stations = tables["stations.csv"];
  std::size_t present = 0;
  for (std::size_t i = 0; i < stations.rows.size(); ++i)
    present += stations.number(i, "appeared_s") <= last + kStepS / 2 && stations.at(i, "disappeared_s").empty();
  EXPECT_GT(present, 0u);
  EXPECT_EQ(at_last, present) << "the last step's truth is incomplete";
}

TEST(BridgeCommand, MissingScenarioFailsWithStatusTwoAndWritesNothing) {
  ScratchDir dir;
  const std::string out = dir.path + "/replay";
  const auto r = run_cli({"bridge", "--scenario", dir.path + "/nope.sumocfg", "--csv-out", out, "--no-dds"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("nope.sumocfg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BridgeCommand, BothClockOptionsTogetherFailWithStatusTwoNamingThemAndWriteNothing) {
  ScratchDir dir;
  const std::string out = dir.path + "/replay";
  const std::string cfg = std::string(V2VLP_SCENARIOS_DIR) + "/highway/highway.sumocfg";
  const auto bridge = run_cli({"bridge", "--scenario", cfg, "--csv-out", out, "--no-dds", "--duration", "0.1",
                               "--aligned-clocks", "--unaligned-clocks"});
  EXPECT_EQ(bridge.exit_status, 2);
  EXPECT_NE(bridge.err.find("--unaligned-clocks and --aligned-clocks"), std::string::npos) << bridge.err;
  EXPECT_FALSE(fs::exists(out));
  const auto demo = run_cli({"demo", "--scenario", "highway", "--duration", "0.1", "--out", dir.path + "/demo",
                             "--aligned-clocks", "--unaligned-clocks"});
  EXPECT_EQ(demo.exit_status, 2);
  EXPECT_NE(demo.err.find("--unaligned-clocks and --aligned-clocks"), std::string::npos) << demo.err;
  EXPECT_FALSE(fs::exists(dir.path + "/demo"));
}

TEST(BridgeCommand, AbsentSumoServerFailsWithStatusTwoAndLeavesNoHalfWrittenFile) {
  ScratchDir dir;
  const std::string out = dir.path + "/replay";
  const auto r = run_cli({"bridge", "--traci", "127.0.0.1:" + std::to_string(free_tcp_port()), "--connect-retries",
                          "1", "--csv-out", out, "--no-dds"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "no file under " << out;
}

}  // namespace
}  // namespace v2vlp::cli_test
