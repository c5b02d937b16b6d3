// v2vlp localizer: one vehicle's LocalizationService on its own participant, until interrupted;
// or, for a simulation (the scale benchmark), the services of several vehicles on one participant.
#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <set>
#include <thread>
#include <vector>

#include "command.hpp"
#include "dds_options.hpp"
#include "options.hpp"
#include "process_usage.hpp"
#include "v2vlp/io/fleet.hpp"
#include "v2vlp/io/light_map.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/participant.hpp"

namespace {

namespace po = boost::program_options;
namespace vp = v2vlp::participants;

std::atomic<bool> g_stop{false};
extern "C" void on_localizer_signal(int) { g_stop = true; }

void print_stats(std::ostream& os, std::uint32_t station, const vp::ServiceStats& s) {
  os << "v2vlp localizer " << station << ": beacons " << s.input.beacons_accepted << "/" << s.input.beacons_received
     << ", samples matched " << s.input.samples_matched << "/" << s.input.samples_received << ", poses published "
     << s.poses_published << " (unpaired " << s.estimator.unpaired << ", moved " << s.estimator.moved
     << ", degenerate " << s.estimator.degenerate << ", no solution " << s.estimator.no_solution << "; window fits "
     << s.estimator.fits << ", ambiguous " << s.estimator.ambiguous << ", poor fit " << s.estimator.poor_fit << ", uncertain " << s.estimator.uncertain
     << ", not converged " << s.estimator.not_converged << ", too few readings " << s.estimator.too_few_readings << ")";
  const auto& m = s.misbehaviour;
  os << ", misbehaving neighbours flagged " << m.flagged << " (heading jumps " << m.heading_jumps << ", speed jumps "
     << m.speed_jumps << ", sideways " << m.sideways << ", misfits " << m.misfits << ", heading disagreements "
     << m.heading_disagreements << "; poses withheld " << m.poses_withheld << ", samples withheld "
     << m.samples_withheld << ")";
  const auto& f = s.fixed_lights;
  if (f.instants)
    os << ", fixed-light fixes " << s.absolute_poses_published << "/" << f.instants << " (degenerate " << f.degenerate
       << ", uncertain " << f.uncertain << ", not converged " << f.not_converged << ", late " << f.late
       << ", invalid " << f.invalid << ")";
  if (s.input.neighbours_expired || s.neighbours_left || s.input.time_resets)
    os << ", neighbours expired " << s.input.neighbours_expired << ", left " << s.neighbours_left << ", time resets "
       << s.input.time_resets << " (pose instances disposed " << s.pose_instances_disposed << ")";
  for (std::size_t r = 0; r < vp::kRejectReasonCount; ++r)
    if (s.input.rejected[r]) os << ", " << vp::to_string(static_cast<vp::RejectReason>(r)) << " " << s.input.rejected[r];
  os << "\n";
}

// "1-250,300,302": station ids and inclusive ranges. Throws std::invalid_argument naming the option.
std::set<std::uint32_t> parse_station_list(const std::string& text) {
  std::set<std::uint32_t> ids;
  auto number = [&](const std::string& t) -> std::uint32_t {
    std::size_t used = 0;
    unsigned long v = 0;
    try {
      if (t.empty() || t[0] == '-' || t[0] == '+') throw std::invalid_argument(t);
      v = std::stoul(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != t.size() || v > 0xffffffffUL)
      throw std::invalid_argument("--station-ids " + text + ": \"" + t + "\" is not a station id");
    return static_cast<std::uint32_t>(v);
  };
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      ids.insert(number(item));
    } else {
      const std::uint32_t first = number(item.substr(0, dash)), last = number(item.substr(dash + 1));
      if (last < first) throw std::invalid_argument("--station-ids " + text + ": empty range " + item);
      for (std::uint64_t id = first; id <= last; ++id) ids.insert(static_cast<std::uint32_t>(id));
    }
    begin = end + 1;
  }
  return ids;
}

// The counters of every service summed, and this process's CPU time and peak memory: one line of
// key=value pairs for scripts (scripts/scale_bench.sh).
void print_totals(std::ostream& os, const std::vector<std::unique_ptr<vp::LocalizationService>>& services,
                  double matched_after_s) {
  std::uint64_t beacons_received = 0, beacons_accepted = 0, samples_received = 0, samples_matched = 0, poses = 0,
                failures = 0;
  for (const auto& service : services) {
    const auto s = service->stats();
    beacons_received += s.input.beacons_received;
    beacons_accepted += s.input.beacons_accepted;
    samples_received += s.input.samples_received;
    samples_matched += s.input.samples_matched;
    poses += s.poses_published + s.absolute_poses_published;
    failures += s.publish_failures;
  }
  const auto usage = v2vlp::app::process_usage();
  os << "v2vlp localizer: totals services=" << services.size() << " beacons_received=" << beacons_received
     << " beacons_accepted=" << beacons_accepted << " samples_received=" << samples_received
     << " samples_matched=" << samples_matched << " poses=" << poses << " publish_failures=" << failures
     << " matched_after_s=" << matched_after_s << " cpu_s=" << usage.cpu_s << " peak_rss_mib=" << usage.peak_rss_mib
     << std::endl;
}

int run_localizer(int argc, char** argv) {
  std::string fleet_file, lights_file;
  std::uint32_t station_id = 0;
  std::string station_list;
  v2vlp::app::DdsOptions dds;
  double stats_interval = 0.0, min_rotation_deg = 0.0, max_gap = 0.0;
  std::string estimators;
  vp::LocalizationServiceOptions options;
  po::options_description opts(
      "v2vlp localizer --fleet FLEET.json (--station-id ID | --station-ids LIST) [options]\n"
      "Runs vehicle ID's localization service: subscribes to v2vlp/beacon and to this vehicle's\n"
      "v2vlp/photodiode samples, publishes v2vlp/relative_pose, until SIGINT or SIGTERM. With --lights\n"
      "and a roof photodiode in the fleet file, it also locates the vehicle itself from the fixed lights\n"
      "it sees and publishes v2vlp/absolute_pose. With --station-ids, one service per listed vehicle,\n"
      "all on this process's participant (a simulation's vehicles, the scale benchmark); at exit a\n"
      "line of totals, CPU time and peak memory.\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("fleet", po::value(&fleet_file)->required(), "FLEET.json: this vehicle's photodiodes")
      ("station-id", po::value(&station_id), "this vehicle's station id (in the fleet file)")
      ("station-ids", po::value(&station_list), "several vehicles' station ids, e.g. 1-250,300 (all in the fleet file)")
      ("min-rotation-deg", po::value(&min_rotation_deg)->default_value(v2vlp::rad_to_deg(options.two_sample.min_rotation_rad)),
       "smallest boresight rotation that makes a pair informative [deg]")
      ("estimators", po::value(&estimators)->default_value("two_sample,window"),
       "comma-separated estimators whose poses are published side by side: two_sample (the seed's "
       "rotation solvers), window (windowed least squares: methods window and snapshot)")
      ("max-beacon-gap", po::value(&max_gap)->default_value(options.matcher.max_beacon_gap_s),
       "widest beacon bracket interpolated across [s]")
      ("all-beacons", "take every station's beacons, not only those of the neighbours in sight (as before the scale benchmark's fix)")
      ("stats-interval", po::value(&stats_interval)->default_value(0.0), "print the counters every S seconds (0: at exit only)")
      ("lights", po::value(&lights_file), "map of fixed lights (JSON, as `v2vlp bridge --lights`)")
      ("day", "weight the readings with the daylight background current (740 uA; default: night, 51 uA)");
  v2vlp::app::add_dds_options(opts, dds);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm)) return *done;
  if (vm.count("station-id") == vm.count("station-ids"))
    throw std::invalid_argument("give exactly one of --station-id ID and --station-ids LIST");
  dds.validate();
  options.two_sample.min_rotation_rad = v2vlp::deg_to_rad(min_rotation_deg);
  options.matcher.max_beacon_gap_s = max_gap;
  if (vm.count("day")) options.window.use_daylight_background();
  options.filter_beacons_by_light = vm.count("all-beacons") == 0;
  options.fixed_light.receiver_noise = options.window.receiver_noise;
  options.estimators.clear();
  for (std::size_t begin = 0; begin <= estimators.size();) {
    const std::size_t end = std::min(estimators.find(',', begin), estimators.size());
    const std::string name = estimators.substr(begin, end - begin);
    if (name != "two_sample" && name != "window")
      throw std::invalid_argument("--estimators: unknown estimator \"" + name + "\" (known: two_sample, window)");
    options.estimators.push_back(name);
    begin = end + 1;
  }

  const bool many = vm.count("station-ids") > 0;
  const std::set<std::uint32_t> ids = many ? parse_station_list(station_list) : std::set<std::uint32_t>{station_id};
  const std::string option = many ? "--station-ids" : "--station-id";
  const auto fleet = v2vlp::io::read_fleet_file(fleet_file);
  std::vector<const v2vlp::VehicleConfig*> egos;
  for (const std::uint32_t id : ids) {
    const v2vlp::VehicleConfig* ego = fleet.find(id);
    if (!ego) throw std::invalid_argument(option + " " + std::to_string(id) + ": not in " + fleet_file);
    egos.push_back(ego);
  }
  // "v2vlp localizer 7" for one vehicle, "v2vlp localizer 1-250" for several.
  const std::string label = "v2vlp localizer " + (many ? station_list : std::to_string(station_id));
  if (!lights_file.empty()) {
    options.fixed_lights = v2vlp::io::read_light_map_file(lights_file).lights;
    for (const auto* ego : egos)
      if (!ego->roof)
        std::cerr << "v2vlp localizer " << ego->station_id << ": no roof photodiode in " << fleet_file
                  << ": the fixed lights of " << lights_file << " are not used\n";
  }

  std::signal(SIGINT, on_localizer_signal);
  std::signal(SIGTERM, on_localizer_signal);
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  std::cerr << label << ": starting" << std::endl;
  const std::string profiles_file = dds.load_profiles();
  const auto participant = dds.make_participant();
  std::vector<std::unique_ptr<vp::LocalizationService>> services;
  for (const auto* ego : egos) services.push_back(std::make_unique<vp::LocalizationService>(participant->get(), *ego, options));
  std::cerr << label << ": running" << (many ? " " + std::to_string(services.size()) + " services" : std::string())
            << " on " << dds.describe() << " (QoS " << profiles_file << ")" << std::endl;
  auto print = [&](double matched_after_s) {
    if (many)
      print_totals(std::cerr, services, matched_after_s);
    else
      print_stats(std::cerr, station_id, services.front()->stats());
  };
  // Discovery, for the benchmark: when every service has matched a beacon and a photodiode writer.
  double matched_after_s = -1.0;
  auto next_stats = clock::now() + std::chrono::duration<double>(stats_interval);
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (many && matched_after_s < 0.0 &&
        std::all_of(services.begin(), services.end(), [](const auto& s) {
          return s->matched_beacon_writers() > 0 && s->matched_photodiode_writers() > 0;
        })) {
      matched_after_s = std::chrono::duration<double>(clock::now() - start).count();
      std::cerr << label << ": every service matched the beacon and photodiode writers " << matched_after_s
                << " s after start" << std::endl;
    }
    if (stats_interval > 0.0 && clock::now() >= next_stats) {
      print(matched_after_s);
      next_stats += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(stats_interval));
    }
  }
  print(matched_after_s);
  return 0;
}

}  // namespace

V2VLP_COMMAND("localizer", "run one vehicle's localization service (relative poses over DDS)", run_localizer);
