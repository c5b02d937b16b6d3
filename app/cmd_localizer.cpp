// v2vlp localizer: one vehicle's LocalizationService on its own participant, until interrupted.
#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include "command.hpp"
#include "dds_options.hpp"
#include "options.hpp"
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

int run_localizer(int argc, char** argv) {
  std::string fleet_file, lights_file;
  std::uint32_t station_id = 0;
  v2vlp::app::DdsOptions dds;
  double stats_interval = 0.0, min_rotation_deg = 0.0, max_gap = 0.0;
  std::string estimators;
  vp::LocalizationServiceOptions options;
  po::options_description opts(
      "v2vlp localizer --fleet FLEET.json --station-id ID [options]\n"
      "Runs vehicle ID's localization service: subscribes to v2vlp/beacon and to this vehicle's\n"
      "v2vlp/photodiode samples, publishes v2vlp/relative_pose, until SIGINT or SIGTERM. With --lights\n"
      "and a roof photodiode in the fleet file, it also locates the vehicle itself from the fixed lights\n"
      "it sees and publishes v2vlp/absolute_pose.\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("fleet", po::value(&fleet_file)->required(), "FLEET.json: this vehicle's photodiodes")
      ("station-id", po::value(&station_id)->required(), "this vehicle's station id (in the fleet file)")
      ("min-rotation-deg", po::value(&min_rotation_deg)->default_value(v2vlp::rad_to_deg(options.two_sample.min_rotation_rad)),
       "smallest boresight rotation that makes a pair informative [deg]")
      ("estimators", po::value(&estimators)->default_value("two_sample,window"),
       "comma-separated estimators whose poses are published side by side: two_sample (the seed's "
       "rotation solvers), window (windowed least squares: methods window and snapshot)")
      ("max-beacon-gap", po::value(&max_gap)->default_value(options.matcher.max_beacon_gap_s),
       "widest beacon bracket interpolated across [s]")
      ("stats-interval", po::value(&stats_interval)->default_value(0.0), "print the counters every S seconds (0: at exit only)")
      ("lights", po::value(&lights_file), "map of fixed lights (JSON, as `v2vlp bridge --lights`)")
      ("day", "weight the readings with the daylight background current (740 uA; default: night, 51 uA)");
  v2vlp::app::add_dds_options(opts, dds);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm)) return *done;
  dds.validate();
  options.two_sample.min_rotation_rad = v2vlp::deg_to_rad(min_rotation_deg);
  options.matcher.max_beacon_gap_s = max_gap;
  if (vm.count("day")) options.window.use_daylight_background();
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

  const auto fleet = v2vlp::io::read_fleet_file(fleet_file);
  const v2vlp::VehicleConfig* ego = fleet.find(station_id);
  if (!ego) throw std::invalid_argument("--station-id " + std::to_string(station_id) + ": not in " + fleet_file);
  if (!lights_file.empty()) {
    options.fixed_lights = v2vlp::io::read_light_map_file(lights_file).lights;
    if (!ego->roof)
      std::cerr << "v2vlp localizer " << station_id << ": no roof photodiode in " << fleet_file
                << ": the fixed lights of " << lights_file << " are not used\n";
  }

  std::signal(SIGINT, on_localizer_signal);
  std::signal(SIGTERM, on_localizer_signal);
  std::cerr << "v2vlp localizer " << station_id << ": starting" << std::endl;
  const std::string profiles_file = dds.load_profiles();
  const auto participant = dds.make_participant();
  vp::LocalizationService service(participant->get(), *ego, options);
  std::cerr << "v2vlp localizer " << station_id << ": running on " << dds.describe() << " (QoS " << profiles_file
            << ")\n";
  using clock = std::chrono::steady_clock;
  auto next_stats = clock::now() + std::chrono::duration<double>(stats_interval);
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (stats_interval > 0.0 && clock::now() >= next_stats) {
      print_stats(std::cerr, station_id, service.stats());
      next_stats += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(stats_interval));
    }
  }
  print_stats(std::cerr, station_id, service.stats());
  return 0;
}

}  // namespace

V2VLP_COMMAND("localizer", "run one vehicle's localization service (relative poses over DDS)", run_localizer);
