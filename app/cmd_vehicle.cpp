// v2vlp vehicle: replays a recorded log (beacons + photodiode samples) onto DDS, keeping the log's
// time stamps as source times.
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <random>
#include <thread>

#include "command.hpp"
#include "dds_options.hpp"
#include "options.hpp"
#include "v2vlp/io/fleet.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/replay_log.hpp"

namespace {

namespace po = boost::program_options;
namespace vp = v2vlp::participants;

std::atomic<bool> g_stop{false};
extern "C" void on_vehicle_signal(int) { g_stop = true; }

int run_vehicle(int argc, char** argv) {
  std::string fleet_file, replay_dir;
  v2vlp::app::DdsOptions dds;
  double rate = 1.0, wait_timeout = 10.0, drop = 0.0;
  unsigned long seed = 1;
  int wait_readers = 0;
  po::options_description opts(
      "v2vlp vehicle --fleet FLEET.json --replay DIR [options]\n"
      "Publishes the beacons (DIR/beacons.csv) and photodiode samples (DIR/photodiode.csv) of a recorded\n"
      "log on v2vlp/beacon and v2vlp/photodiode, in time order, paced by the log's time stamps\n"
      "(which travel as the samples' source times). Malformed rows are reported and skipped.\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("fleet", po::value(&fleet_file)->required(), "FLEET.json: the vehicles' sizes and LEDs (for the beacons)")
      ("replay", po::value(&replay_dir)->required(), "directory with beacons.csv and photodiode.csv")
      ("rate", po::value(&rate)->default_value(1.0), "replay speed: 1 = real time, 2 = twice as fast")
      ("wait-readers", po::value(&wait_readers)->default_value(0),
       "before replaying, wait until this many readers matched both topics")
      ("wait-timeout", po::value(&wait_timeout)->default_value(10.0), "at most this long for --wait-readers [s]")
      ("drop", po::value(&drop)->default_value(0.0),
       "lose each beacon and photodiode sample with this probability, in [0, 1) (radio loss)")
      ("seed", po::value(&seed)->default_value(1), "seed of the --drop draws");
  v2vlp::app::add_dds_options(opts, dds);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm)) return *done;
  dds.validate();
  if (!(std::isfinite(rate) && rate > 0.0)) throw std::invalid_argument("--rate must be finite and > 0");
  if (!(std::isfinite(wait_timeout) && wait_timeout >= 0.0)) throw std::invalid_argument("--wait-timeout must be >= 0");
  if (!(drop >= 0.0 && drop < 1.0)) throw std::invalid_argument("--drop must be in [0, 1)");
  std::mt19937_64 loss_rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  const auto fleet = v2vlp::io::read_fleet_file(fleet_file);
  const auto log = vp::read_replay_log(replay_dir, fleet.vehicles);
  for (const auto& e : log.errors) std::cerr << "v2vlp vehicle: skipped: " << e << "\n";
  std::cerr << "v2vlp vehicle: " << log.beacons << " beacons, " << log.samples << " photodiode samples, "
            << log.errors.size() << " rows skipped\n";

  const std::string profiles_file = dds.load_profiles();
  std::cerr << "v2vlp vehicle: QoS profiles " << profiles_file << "\n";
  const auto participant = dds.make_participant();
  {
    vp::BeaconPublisher beacons(participant->get());
    vp::PhotodiodePublisher samples(participant->get());
    std::signal(SIGINT, on_vehicle_signal);
    std::signal(SIGTERM, on_vehicle_signal);

    using clock = std::chrono::steady_clock;
    if (wait_readers > 0) {
      const auto deadline = clock::now() + std::chrono::duration<double>(wait_timeout);
      while (!g_stop && (beacons.matched_readers() < wait_readers || samples.matched_readers() < wait_readers)) {
        if (clock::now() > deadline) {
          std::cerr << "v2vlp vehicle: only " << std::min(beacons.matched_readers(), samples.matched_readers())
                    << " of " << wait_readers << " readers matched after " << wait_timeout << " s\n";
          return 1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    std::size_t published = 0, refused = 0, lost = 0;
    if (!log.events.empty()) {
      const double t0 = log.events.front().time_s;
      const auto start = clock::now();
      for (const auto& e : log.events) {
        if (g_stop) break;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<clock::duration>(
                                                  std::chrono::duration<double>((e.time_s - t0) / rate)));
        if (drop > 0.0 && uniform(loss_rng) < drop) {
          ++lost;
          continue;
        }
        const bool ok = e.is_beacon ? beacons.publish(e.beacon) : samples.publish(e.sample);
        ++(ok ? published : refused);
      }
    }
    std::cerr << "v2vlp vehicle: published " << published << " samples" << (refused ? ", DDS refused " : "")
              << (refused ? std::to_string(refused) : std::string()) << (lost ? ", lost " + std::to_string(lost) + " (--drop)" : std::string())
              << (g_stop ? " (interrupted)" : "") << "\n";
  }
  return log.errors.empty() ? 0 : 3;
}

}  // namespace

V2VLP_COMMAND("vehicle", "replay a recorded log (beacons, photodiode samples) onto DDS", run_vehicle);
