// v2vlp bridge: SUMO (embedded, or a TraCI server) -> every vehicle's beacons, photodiode
// samples and ground truth, published over DDS and/or written as replay CSVs.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "command.hpp"
#include "dds_options.hpp"
#include "demo_support.hpp"
#include "options.hpp"
#include "process_usage.hpp"
#include "v2vlp/io/light_map.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp/sim_bridge/lossy_sink.hpp"
#include "v2vlp/sim_bridge/csv_sink.hpp"
#include "v2vlp/sim_bridge/dds_sink.hpp"
#include "v2vlp/sim_bridge/traffic.hpp"

namespace {

namespace po = boost::program_options;
namespace vp = v2vlp::participants;
namespace sb = v2vlp::sim_bridge;

// Exit status when SUMO fails mid-run (2: the run could not start, bad options).
constexpr int kExitSumoFailed = 3;

double positive(const po::variables_map& vm, const char* name) {
  const double v = vm[name].as<double>();
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string("--") + name + " must be finite and > 0");
  return v;
}

int run_bridge(int argc, char** argv) {
  std::string scenario, traci, fleet, csv_out, lights_file;
  int traci_order = 1, connect_retries = 10;
  v2vlp::app::DdsOptions dds_options;
  long seed = 1;
  double attenuation = 0.0;
  po::options_description opts(
      "v2vlp bridge (--scenario FILE.sumocfg | --traci HOST:PORT) [options]\n"
      "Steps SUMO and plays every vehicle's compass, odometry, LEDs and photodiodes: publishes\n"
      "v2vlp/beacon, v2vlp/photodiode, v2vlp/ground_truth and v2vlp/station_info (SUMO id per\n"
      "station) over DDS (times in the payload are simulation time) and/or writes the replay\n"
      "files of `v2vlp vehicle --replay DIR`\n"
      "(beacons.csv, photodiode.csv, truth.csv, links.csv, stations.csv, fleet.json, gnss.csv)\n"
      "into --csv-out. Stops at --duration, the scenario's end, the end of traffic, or SIGINT/SIGTERM.\n"
      "When SUMO fails mid-run (a TraCI server that dies) it names the failure, finishes the files\n"
      "with every whole step up to it and exits with status 3.\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("scenario", po::value(&scenario), "SUMO scenario (.sumocfg), run in this process through libsumo")
      ("traci", po::value(&traci), "connect to a SUMO server (sumo --remote-port P) through libtraci instead")
      ("traci-order", po::value(&traci_order)->default_value(1), "this client's place among the server's TraCI clients")
      ("connect-retries", po::value(&connect_retries)->default_value(10), "TraCI connection attempts, one per second")
      ("step-length", po::value<double>()->default_value(0.05), "SUMO step length [s] (libsumo; a TraCI server has its own)")
      ("fleet", po::value(&fleet)->default_value("single"), "sensors: single | multiface")
      ("beacon-hz", po::value<double>()->default_value(20.0), "beacon rate per vehicle [Hz]")
      ("sample-hz", po::value<double>()->default_value(100.0), "photodiode sample rate [Hz]")
      ("day", "daylight background noise")
      ("night", "night background noise (default)")
      ("attenuation-db-per-m", po::value(&attenuation)->default_value(0.0), "rain/fog extinction [dB/m]")
      ("seed", po::value(&seed)->default_value(1), "seed of every random draw (SUMO's and the sensors')")
      ("realtime", po::value<double>()->default_value(0.0), "simulated seconds per wall second (0: as fast as possible)")
      ("duration", po::value<double>(), "simulated seconds to run (default: the scenario's end)")
      ("wait-for-readers", po::value<int>()->default_value(0),
       "before the first step, wait (up to 10 minutes) until this many readers each of beacons and of "
       "photodiode samples have matched (e.g. one per localization service), and say how long discovery took")
      ("warmup", po::value<double>(),
       "simulated seconds left out of a last \"measured\" line (rates over the rest of the run, CPU "
       "time, peak memory: scripts/scale_bench.sh)")
      ("csv-out", po::value(&csv_out), "write the replay CSVs into this directory")
      ("lights", po::value(&lights_file),
       "map of fixed lights (tunnel, garage: scenarios/tunnel/tunnel.lights.json) that the cars' roof "
       "photodiodes see; their samples carry the light's id as tx_station_id")
      ("no-dds", "do not publish over DDS (with --csv-out)")
      ("drop", po::value<double>()->default_value(0.0),
       "lose each beacon and photodiode sample on its way to DDS with this probability, in [0, 1) "
       "(radio loss; the CSV files keep everything)");
  v2vlp::app::add_clock_options(opts);
  v2vlp::app::add_dds_options(opts, dds_options);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm)) return *done;
  if (vm.count("scenario") == vm.count("traci"))
    throw std::invalid_argument("give exactly one of --scenario FILE.sumocfg and --traci HOST:PORT");
  if (vm.count("day") && vm.count("night")) throw std::invalid_argument("--day and --night exclude each other");
  const bool dds = !vm.count("no-dds");
  if (dds) dds_options.validate();
  if (!dds && csv_out.empty()) throw std::invalid_argument("--no-dds without --csv-out: nothing to do");
  const double realtime = vm["realtime"].as<double>();
  if (!(std::isfinite(realtime) && realtime >= 0.0)) throw std::invalid_argument("--realtime must be >= 0");
  const double duration = vm.count("duration") ? positive(vm, "duration") : std::numeric_limits<double>::infinity();

  sb::BridgeConfig config;
  config.fleet = sb::parse_fleet_kind(fleet);
  config.beacon_period_s = 1.0 / positive(vm, "beacon-hz");
  config.sample_period_s = 1.0 / positive(vm, "sample-hz");
  config.unaligned_beacon_clocks = v2vlp::app::unaligned_clocks(vm);
  config.optics.lighting = vm.count("day") ? sb::Lighting::day : sb::Lighting::night;
  config.optics.attenuation_db_per_m = attenuation;
  config.seed = static_cast<std::uint64_t>(seed);
  if (!lights_file.empty()) config.fixed_lights = v2vlp::io::read_light_map_file(lights_file).lights;
  config.validate();

  std::unique_ptr<sb::TrafficSimulation> traffic;
  if (vm.count("scenario")) {
    if (!std::filesystem::is_regular_file(scenario))
      throw std::invalid_argument("--scenario " + scenario + ": no such file");
    sb::LibsumoOptions o;
    o.sumocfg = scenario;
    o.step_length_s = positive(vm, "step-length");
    o.seed = seed;
    traffic = sb::make_libsumo_simulation(o);
  } else {
    sb::LibtraciOptions o = sb::parse_traci_address(traci);
    o.order = traci_order;
    if (connect_retries < 1) throw std::invalid_argument("--connect-retries must be >= 1");
    o.connect_retries = connect_retries;
    if (!vm["step-length"].defaulted())
      std::cerr << "v2vlp bridge: --step-length ignored: the TraCI server owns the step length\n";
    // A server that is not there (or goes away) must be an error message, not SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    traffic = sb::make_libtraci_simulation(o);
  }
  std::cerr << "v2vlp bridge: " << traffic->version().text << ", step " << traffic->step_length_s() << " s, fleet "
            << fleet << ", " << sb::to_string(config.optics.lighting) << "\n";

  v2vlp::app::install_stop_signals();
  sb::Bridge bridge(*traffic, config);
  v2vlp::app::CountingSink counts;
  bridge.add_sink(counts);

  std::optional<v2vlp::app::StagedDirectory> staged;
  std::unique_ptr<sb::CsvSink> csv;
  std::unique_ptr<v2vlp::app::LinksCsvSink> links;
  if (!csv_out.empty()) {
    staged.emplace(csv_out);
    csv = std::make_unique<sb::CsvSink>(staged->staging());
    links = std::make_unique<v2vlp::app::LinksCsvSink>(staged->staged("links.csv"));
    bridge.add_sink(*csv);
    bridge.add_sink(*links);
  }
  std::unique_ptr<vp::OwnedParticipant> participant;
  std::unique_ptr<sb::DdsSink> dds_sink;
  std::unique_ptr<sb::LossySink> lossy;
  if (dds) {
    dds_options.load_profiles();
    vp::register_types();
    participant = dds_options.make_participant();
    dds_sink = std::make_unique<sb::DdsSink>(participant->get());
    lossy = std::make_unique<sb::LossySink>(*dds_sink, vm["drop"].as<double>(), config.seed);
    bridge.add_sink(*lossy);
  }

  if (const int readers = vm["wait-for-readers"].as<int>(); readers > 0 && dds_sink) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now(), give_up = start + std::chrono::minutes(10);
    auto matched = [&] {
      return dds_sink->matched_beacon_readers() >= readers && dds_sink->matched_photodiode_readers() >= readers;
    };
    while (!matched() && !v2vlp::app::g_stop_requested && clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::cerr << "v2vlp bridge: discovery: " << dds_sink->matched_beacon_readers() << " beacon and "
              << dds_sink->matched_photodiode_readers() << " photodiode readers matched (of " << readers << ") after "
              << std::chrono::duration<double>(clock::now() - start).count() << " s" << std::endl;
  }

  v2vlp::app::LoopOptions loop;
  loop.duration_s = duration;
  loop.realtime = realtime;
  loop.label = "v2vlp bridge: ";
  if (vm.count("warmup")) {
    loop.warmup_s = vm["warmup"].as<double>();
    if (!(std::isfinite(loop.warmup_s) && loop.warmup_s >= 0.0)) throw std::invalid_argument("--warmup must be >= 0");
  }
  v2vlp::app::LoopResult result;
  // SUMO failing mid-run (a TraCI server killed, a scenario error) ends the run with an error,
  // but what was made up to the last whole step is kept: the files are finished and committed.
  std::optional<sb::TrafficError> failure;
  const double start_s = bridge.time_s();
  try {
    result = v2vlp::app::run_bridge_loop(bridge, *traffic, counts, loop);
  } catch (const sb::TrafficError& e) {
    failure = e;
    result.end_time_s = counts.steps() > 0 ? counts.last_step_s() : start_s;  // what the files hold
    std::cerr << "v2vlp bridge: error: " << e.what() << std::endl;
  }

  const auto& c = bridge.counters();
  std::cerr << "v2vlp bridge: " << (failure ? "stopped by the SUMO failure" : result.interrupted ? "interrupted" : "done")
            << " at t = " << result.end_time_s << " s";
  if (!failure) std::cerr << " after " << result.wall_s << " s";
  std::cerr << ": " << c.steps << " steps, " << c.appeared << " vehicles (" << c.disappeared << " left), "
            << c.teleports << " teleports, " << c.beacons << " beacons, " << c.samples << " photodiode samples, "
            << c.truths << " truth rows";
  if (dds_sink) std::cerr << ", " << dds_sink->rejected().total() << " refused by DDS";
  if (lossy && (lossy->dropped_beacons() || lossy->dropped_samples()))
    std::cerr << ", " << lossy->dropped_beacons() << " beacons and " << lossy->dropped_samples() << " samples lost (--drop)";
  std::cerr << "\n";
  if (vm.count("warmup")) {
    // One line of key=value pairs for scripts: the counts after the warm-up and the wall time
    // they took. Without a finished warm-up the rates are those of nothing (zero).
    const auto& w = result.warmup_counters;
    const bool warm = result.warmed_up;
    const auto usage = v2vlp::app::process_usage();
    std::cerr << "v2vlp bridge: measured from_s=" << (warm ? result.warmup_end_time_s : result.end_time_s)
              << " sim_s=" << (warm ? result.end_time_s - result.warmup_end_time_s : 0.0)
              << " wall_s=" << (warm ? result.wall_s - result.warmup_wall_s : 0.0)
              << " vehicles=" << counts.vehicles() << " beacons=" << (warm ? c.beacons - w.beacons : 0)
              << " samples=" << (warm ? c.samples - w.samples : 0) << " truths=" << (warm ? c.truths - w.truths : 0)
              << " refused=" << (dds_sink ? dds_sink->rejected().total() : 0) << " cpu_s=" << usage.cpu_s
              << " peak_rss_mib=" << usage.peak_rss_mib << std::endl;
  }
  if (csv) {
    csv->finish();
    links->finish();
    staged->commit();
    std::cerr << "v2vlp bridge: replay files in " << csv_out << " (" << links->rows() << " link rows"
              << (failure ? ", complete up to the failure" : "") << ")\n";
  }
  return failure ? kExitSumoFailed : 0;
}

}  // namespace

V2VLP_COMMAND("bridge", "SUMO co-simulation: publish beacons, photodiode samples and truth over DDS", run_bridge);
