// v2vlp demo: the whole system on simulated traffic, in one process: for each scenario and
// fleet, embedded SUMO -> bridge -> DDS (a fresh domain) -> one LocalizationService per vehicle
// -> a relative-pose recorder; then the evaluation over all runs.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <iostream>
#include <map>
#include <thread>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "dds_options.hpp"
#include "demo_support.hpp"
#include "options.hpp"
#include "v2vlp/evaluation/evaluate.hpp"
#include "v2vlp/evaluation/report.hpp"
#include "v2vlp/evaluation/targets.hpp"
#include "v2vlp/io/light_map.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp/sim_bridge/csv_sink.hpp"
#include "v2vlp/sim_bridge/dds_sink.hpp"
#include "v2vlp/sim_bridge/lossy_sink.hpp"
#include "v2vlp/sim_bridge/traffic.hpp"

extern char** environ;

namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;
namespace vp = v2vlp::participants;
namespace sb = v2vlp::sim_bridge;
namespace ev = v2vlp::evaluation;
using v2vlp::app::g_stop_requested;

const std::vector<std::string> kScenarios = {"urban", "highway", "roundabout", "tunnel"};

// Poses still in flight after the bridge's last step: DDS delivers within the process in well
// under this idle time; `kDrainLimit` bounds a localizer that keeps publishing.
constexpr std::chrono::milliseconds kDrainIdle{300};
constexpr std::chrono::milliseconds kDrainLimit{10000};

// The scenarios directory: --scenarios-dir, else next to the executable (the source tree's
// scenarios/ beside the build tree, or the installed share/v2vlp/scenarios).
std::string find_scenarios_dir(const std::string& given) {
  if (!given.empty()) {
    if (!fs::is_directory(given)) throw std::invalid_argument("--scenarios-dir " + given + ": no such directory");
    return given;
  }
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  if (!ec) {
    for (const fs::path& c : {exe_dir.parent_path().parent_path() / "scenarios",
                              exe_dir.parent_path() / "share" / "v2vlp" / "scenarios"}) {
      if (fs::is_regular_file(c / "highway" / "highway.sumocfg", ec)) return c.string();
    }
  }
  throw std::runtime_error("no scenarios/ directory found next to the executable; give one with --scenarios-dir");
}

struct RunSpec {
  std::string scenario, fleet, sumocfg, dir;
  std::string lights;  // <scenario>/<scenario>.lights.json when the scenario has fixed lights, else ""
  int domain = 0;
};

struct Settings {
  // The scenarios' full 60 s: the six runs take about six minutes on two cores.
  double duration_s = 60.0;
  sb::Lighting lighting = sb::Lighting::night;
  long seed = 1;
  double drop = 0.0;  // radio loss of beacons and samples on their way to the localizers
  bool unaligned_clocks = true;  // BridgeConfig::unaligned_beacon_clocks
};

struct RunOutcome {
  bool interrupted = false;
  double end_time_s = 0.0, wall_s = 0.0;
  std::uint64_t vehicles = 0, samples = 0, poses = 0;
};

// One scenario with one fleet; every output file lands in spec.dir, or none of them.
RunOutcome run_one(const RunSpec& spec, const Settings& settings) {
  const std::string label = "v2vlp demo " + spec.scenario + "/" + spec.fleet + ": ";
  v2vlp::app::StagedDirectory staged(spec.dir);
  vp::OwnedParticipant participant(spec.domain);

  sb::LibsumoOptions so;
  so.sumocfg = spec.sumocfg;
  so.seed = settings.seed;
  auto traffic = sb::make_libsumo_simulation(so);

  sb::BridgeConfig config;
  config.fleet = sb::parse_fleet_kind(spec.fleet);
  config.optics.lighting = settings.lighting;
  config.seed = static_cast<std::uint64_t>(settings.seed);
  config.unaligned_beacon_clocks = settings.unaligned_clocks;
  if (!spec.lights.empty()) config.fixed_lights = v2vlp::io::read_light_map_file(spec.lights).lights;

  // Sinks before the bridge, so that the bridge goes first; the participant outlives them all.
  v2vlp::app::CountingSink counts;
  v2vlp::app::FitDiagnostics diagnostics;  // outlives the services (they report to it) and the recorder
  v2vlp::app::PoseCsvRecorder recorder(participant.get(), staged.staged("poses.csv"), &diagnostics);
  // The localizers' messages (rejected inputs: expected when noise drives a reading below zero)
  // go to a file beside the poses rather than through the progress lines.
  std::ofstream log_file(staged.staged("localizer.log"));
  std::mutex log_mutex;
  std::uint64_t log_lines = 0;
  vp::LocalizationServiceOptions service_options;
  service_options.log = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(log_mutex);
    log_file << line << '\n';
    ++log_lines;
  };
  service_options.window.on_fit = [&diagnostics](const vp::WindowFitReport& r) { diagnostics.on_fit(r); };
  if (settings.lighting == sb::Lighting::day) service_options.window.use_daylight_background();
  service_options.fixed_light.receiver_noise = service_options.window.receiver_noise;
  service_options.fixed_lights = config.fixed_lights;
  // The vehicles' own positions from the fixed lights, when the scenario has them.
  std::optional<v2vlp::app::FixCsvRecorder> fixes;
  if (!spec.lights.empty()) fixes.emplace(participant.get(), staged.staged("fixes.csv"));
  v2vlp::app::LocalizerPerVehicle localizers(participant.get(), service_options);
  sb::CsvSink csv(staged.staging());
  v2vlp::app::LinksCsvSink links(staged.staged("links.csv"));
  sb::DdsSink dds(participant.get());
  sb::LossySink lossy(dds, settings.drop, config.seed);
  sb::Bridge bridge(*traffic, config);
  bridge.add_sink(counts);
  bridge.add_sink(diagnostics);  // the truth before the services can ask for it
  bridge.add_sink(localizers);  // a new vehicle's readers exist before the DDS sink publishes for it
  bridge.add_sink(csv);
  bridge.add_sink(links);
  bridge.add_sink(lossy);

  std::cerr << label << traffic->version().text << ", DDS domain " << spec.domain << ", "
            << sb::to_string(settings.lighting) << std::endl;
  v2vlp::app::LoopOptions loop;
  loop.duration_s = settings.duration_s;
  loop.label = label;
  const auto result = v2vlp::app::run_bridge_loop(bridge, *traffic, counts, loop);
  diagnostics.close();
  recorder.drain(kDrainIdle, kDrainLimit);
  if (fixes) fixes->drain(kDrainIdle, kDrainLimit);
  const vp::ServiceStats stats = localizers.totals();
  localizers.clear();
  recorder.finish();
  if (fixes) fixes->finish();
  {
    std::lock_guard<std::mutex> lock(log_mutex);
    log_file.close();
  }
  csv.finish();
  links.finish();
  staged.commit();

  RunOutcome out;
  out.interrupted = result.interrupted;
  out.end_time_s = result.end_time_s;
  out.wall_s = result.wall_s;
  out.vehicles = localizers.created();
  out.samples = counts.samples();
  out.poses = recorder.rows();
  std::cerr << label << (result.interrupted ? "interrupted" : "done") << " at t = " << result.end_time_s << " s in "
            << result.wall_s << " s: " << out.vehicles << " vehicles, " << out.samples << " photodiode samples ("
            << stats.input.samples_matched << " matched by the localizers), " << out.poses << " relative poses, "
            << links.rows() << " link instants";
  if (fixes) std::cerr << ", " << fixes->rows() << " fixes from the fixed lights";
  if (log_lines) std::cerr << ", " << log_lines << " localizer messages in localizer.log";
  if (dds.rejected().total()) std::cerr << ", " << dds.rejected().total() << " refused by DDS";
  std::cerr << std::endl;
  // Why fits published nothing: where a reader of the report sees coverage missing.
  const vp::EstimatorStats& e = stats.estimator;
  std::cerr << label << e.fits << " window/snapshot fits: " << e.solved << " poses (two-sample included, "
            << e.ambiguous << " ambiguous); not published: " << e.poor_fit << " poor fit, " << e.uncertain
            << " uncertain, " << e.degenerate << " degenerate, " << e.not_converged << " not converged, "
            << e.no_observations << " no usable reading; not fitted: " << e.too_few_readings << " too few readings"
            << std::endl;
  // Honest SUMO traffic: a flag here is a false alarm of the misbehaviour detector.
  const vp::MisbehaviourStats& m = stats.misbehaviour;
  std::cerr << label << m.flagged << " neighbours flagged as misbehaving (" << m.violations() << " violations), "
            << m.poses_withheld << " poses withheld" << std::endl;
  return out;
}

// Runs each spec as `v2vlp demo --scenario S --fleet F <common>` in a child process, at most
// `jobs` at a time; a stop signal is passed on to the children, which end their runs cleanly.
// Returns the specs whose child succeeded; throws when one failed.
std::vector<RunSpec> run_children(const std::vector<RunSpec>& specs, const std::vector<std::string>& common, int jobs) {
  std::error_code ec;
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("cannot find this executable for --jobs: " + ec.message());
  std::map<pid_t, std::size_t> running;
  std::vector<RunSpec> succeeded;
  std::vector<std::string> failed;
  // Longest runs first, so that the last one to end is not a long one started late: highway
  // platoons keep many links in view, and three faces per end triple the readings.
  const auto cost = [](const RunSpec& r) {
    const int scenario = r.scenario == "highway" ? 4 : r.scenario == "roundabout" || r.scenario == "tunnel" ? 2 : 1;
    return scenario * (r.fleet == "multiface" ? 3 : 1);
  };
  std::vector<std::size_t> order(specs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(specs[a]) > cost(specs[b]); });
  std::size_t next = 0;
  bool forwarded = false;
  while (next < specs.size() || !running.empty()) {
    while (!g_stop_requested && next < specs.size() && static_cast<int>(running.size()) < jobs) {
      const RunSpec& spec = specs[order[next]];
      std::vector<std::string> args = {exe, "demo", "--scenario", spec.scenario, "--fleet", spec.fleet};
      args.insert(args.end(), common.begin(), common.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw std::runtime_error("cannot start " + exe);
      running[pid] = order[next++];
    }
    if (g_stop_requested && !forwarded) {
      for (const auto& [pid, i] : running) ::kill(pid, SIGTERM);
      forwarded = true;
      next = specs.size();
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const RunSpec& spec = specs[it->second];
    // Exit status 1: the child was stopped by a signal but finished its files.
    if (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || (WEXITSTATUS(status) == 1 && g_stop_requested)))
      succeeded.push_back(spec);
    else
      failed.push_back(spec.scenario + "/" + spec.fleet);
    running.erase(it);
  }
  if (!failed.empty()) {
    std::string names;
    for (const auto& f : failed) names += (names.empty() ? "" : ", ") + f;
    throw std::runtime_error("run(s) failed: " + names + " (see the messages above)");
  }
  // The report lists runs in the order asked for, whatever order they ended in.
  std::vector<RunSpec> ordered;
  for (const RunSpec& s : specs)
    for (const RunSpec& d : succeeded)
      if (d.dir == s.dir) ordered.push_back(d);
  return ordered;
}

int run_demo(int argc, char** argv) {
  std::string scenario = "all", fleet = "both", out = "out/demo", scenarios_dir;
  std::optional<std::string> profiles;
  Settings settings;
  int jobs = 2;
  po::options_description opts(
      "v2vlp demo [options]\n"
      "Runs the whole system on simulated traffic, all in this process: for each scenario and fleet,\n"
      "SUMO (embedded) moves the vehicles, the bridge publishes every vehicle's beacons and\n"
      "photodiode samples on a fresh DDS domain, one localization service per vehicle answers on\n"
      "v2vlp/relative_pose, and a recorder writes the answers. Then the evaluation compares them\n"
      "with the ground truth.\n\n"
      "Writes OUT/<scenario>/<fleet>/: poses.csv (as `v2vlp record`, then the gnss_diff baseline's\n"
      "rows, which `v2vlp eval --gnss` recomputes and replaces), truth.csv, links.csv, the\n"
      "replay files (beacons.csv, photodiode.csv, stations.csv, fleet.json, gnss.csv), localizer.log,\n"
      "fixes.csv where the scenario has fixed lights (tunnel: the cars' own positions from them)\n"
      "and the plots; and OUT/report.json, OUT/report.md over all runs. Prints the report's tables,\n"
      "the plots, and per run why fits published nothing (poor fit, uncertain, ...).\n"
      "Defaults: four scenarios x two fleets, the scenarios' full 60 s of traffic each (about eight\n"
      "minutes on two cores; --duration 15 for a quick look).\n"
      "Runs go --jobs at a time in child processes (embedded SUMO is one simulation per process).\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("scenario", po::value(&scenario)->default_value(scenario), "urban | highway | roundabout | tunnel | all")
      ("fleet", po::value(&fleet)->default_value(fleet), "single | multiface | both")
      ("duration", po::value(&settings.duration_s)->default_value(settings.duration_s),
       "simulated seconds per run (at most the scenario's end)")
      ("out", po::value(&out)->default_value(out), "output directory")
      ("day", "daylight background noise (default: night)")
      ("seed", po::value(&settings.seed)->default_value(settings.seed), "seed of every random draw")
      ("drop", po::value(&settings.drop)->default_value(settings.drop),
       "lose each beacon and photodiode sample on its way to the localizers with this probability, "
       "in [0, 1) (radio loss; truth, links and replay files keep everything)")
      ("scenarios-dir", po::value(&scenarios_dir), "where <name>/<name>.sumocfg are (default: found next to the executable)")
      ("jobs,j", po::value(&jobs)->default_value(jobs), "runs at the same time (child processes)")
      ("no-plots", "write report.json and report.md only");
  v2vlp::app::add_clock_options(opts);
  v2vlp::app::add_profiles_option(opts, profiles);
  po::options_description hidden;
  hidden.add_options()("run-only", "the runs without the evaluation (the child processes of --jobs)");
  po::options_description all;
  all.add(opts).add(hidden);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, all, vm, nullptr, nullptr, &opts)) return *done;
  const bool run_only = vm.count("run-only") > 0;
  if (run_only) jobs = 1;
  if (jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  if (!(std::isfinite(settings.duration_s) && settings.duration_s > 0.0))
    throw std::invalid_argument("--duration must be finite and > 0");
  if (vm.count("day")) settings.lighting = sb::Lighting::day;
  if (!(settings.drop >= 0.0 && settings.drop < 1.0)) throw std::invalid_argument("--drop must be in [0, 1)");
  settings.unaligned_clocks = v2vlp::app::unaligned_clocks(vm);

  std::vector<std::string> scenarios;
  if (scenario == "all") {
    scenarios = kScenarios;
  } else if (std::find(kScenarios.begin(), kScenarios.end(), scenario) != kScenarios.end()) {
    scenarios = {scenario};
  } else {
    throw std::invalid_argument("--scenario must be urban, highway, roundabout, tunnel or all, not '" + scenario + "'");
  }
  std::vector<std::string> fleets;
  if (fleet == "both") {
    fleets = {"single", "multiface"};
  } else {
    fleets = {sb::to_string(sb::parse_fleet_kind(fleet))};
  }
  const std::string dir = fs::absolute(find_scenarios_dir(scenarios_dir)).string();

  vp::load_profiles(profiles);
  vp::register_types();
  v2vlp::app::install_stop_signals();

  const auto start = std::chrono::steady_clock::now();
  std::vector<RunSpec> specs;
  for (const std::string& s : scenarios) {
    for (const std::string& f : fleets) {
      RunSpec spec;
      spec.scenario = s;
      spec.fleet = f;
      spec.sumocfg = dir + "/" + s + "/" + s + ".sumocfg";
      spec.dir = out + "/" + s + "/" + f;
      if (fs::is_regular_file(dir + "/" + s + "/" + s + ".lights.json")) spec.lights = dir + "/" + s + "/" + s + ".lights.json";
      spec.domain = v2vlp::app::demo_domain_id(static_cast<int>(specs.size()));
      specs.push_back(spec);
    }
  }
  std::vector<RunSpec> finished;
  if (jobs > 1 && specs.size() > 1) {
    // Embedded SUMO is one simulation per process: parallel runs are child processes of this
    // command, each running one scenario and fleet (on a domain from its own pid).
    std::vector<std::string> common = {"--duration", std::to_string(settings.duration_s), "--out", out, "--seed",
                                       std::to_string(settings.seed), "--scenarios-dir", dir, "--run-only"};
    if (settings.lighting == sb::Lighting::day) common.push_back("--day");
    if (settings.drop > 0.0) common.insert(common.end(), {"--drop", std::to_string(settings.drop)});
    if (!settings.unaligned_clocks) common.push_back("--aligned-clocks");
    if (profiles) common.insert(common.end(), {"--profiles", *profiles});
    finished = run_children(specs, common, jobs);
  } else {
    for (const RunSpec& spec : specs) {
      if (g_stop_requested) break;
      run_one(spec, settings);
      finished.push_back(spec);
    }
  }
  if (run_only) return g_stop_requested ? 1 : 0;
  std::vector<ev::RunFiles> done;
  for (const RunSpec& spec : finished) {
    ev::RunFiles files;
    files.scenario = spec.scenario;
    files.fleet = spec.fleet;
    files.poses_path = spec.dir + "/poses.csv";
    files.truth_path = spec.dir + "/truth.csv";
    files.links_path = spec.dir + "/links.csv";
    files.gnss_path = spec.dir + "/gnss.csv";  // the gnss_diff baseline
    if (!spec.lights.empty()) {  // the cars' own positions from the scenario's fixed lights
      files.fixes_path = spec.dir + "/fixes.csv";
      files.lights_path = spec.lights;
    }
    files.plot_dir = spec.scenario + "/" + spec.fleet;
    done.push_back(files);
  }
  if (done.empty()) throw std::runtime_error("interrupted before the first run ended");

  std::cerr << "v2vlp demo: evaluating " << done.size() << " run(s)" << std::endl;
  std::vector<ev::RunInput> inputs;
  for (const auto& f : done) inputs.push_back(ev::load_run(f));
  const ev::Report report = ev::evaluate(inputs, ev::Options{});
  // poses.csv gets the baseline beside the localizers' methods (evaluating it again with
  // gnss.csv replaces those rows by the same computation).
  for (std::size_t i = 0; i < report.runs.size() && i < done.size(); ++i)
    v2vlp::app::append_pose_rows(done[i].poses_path, report.runs[i].gnss_diff_poses);
  // Issue 6's targets are stated for the urban scenario: checked there, under this run's lighting.
  const ev::Lighting lighting = settings.lighting == sb::Lighting::day ? ev::Lighting::day : ev::Lighting::night;
  std::vector<ev::TargetsCheck> targets;
  for (const ev::RunResult& run : report.runs)
    if (run.scenario == "urban") targets.push_back(ev::check_targets(run, lighting, report.options));
  const ev::WrittenFiles written = ev::write_report(report, out, vm.count("no-plots") == 0, &targets);
  for (const auto& w : written.warnings) std::cerr << "v2vlp demo: warning: " << w << "\n";
  for (const ev::RunResult& run : report.runs) {
    for (const auto& msg : run.rejected) std::cerr << "v2vlp demo: " << msg << "\n";
    std::cout << "## " << run.scenario << " / " << run.fleet << "\n\n" << ev::run_table_markdown(run) << "\n";
    for (const ev::TargetsCheck& c : targets)
      if (c.scenario == run.scenario && c.fleet == run.fleet)
        std::cout << "Targets (issue 6), " << c.scenario << " / " << c.fleet << ", " << ev::to_string(c.lighting)
                  << ":\n\n" << ev::targets_markdown(c) << "\n";
  }
  std::cout << "report: " << written.report_json << "\n        " << written.report_md << "\n";
  for (const auto& p : written.plots) std::cout << "plot:   " << p << "\n";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "v2vlp demo: " << (g_stop_requested ? "interrupted; report over the runs that ended, " : "")
            << "finished in " << static_cast<long>(wall + 0.5) << " s" << std::endl;
  return g_stop_requested ? 1 : 0;
}

}  // namespace

V2VLP_COMMAND("demo", "the whole system on simulated traffic: SUMO, DDS, localizers, evaluation report", run_demo);
