// v2vlp record: writes every RelativePose on the domain to a CSV file.
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "command.hpp"
#include "dds_options.hpp"
#include "fixes_csv.hpp"
#include "options.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/subscribers.hpp"

namespace {

namespace po = boost::program_options;
namespace vp = v2vlp::participants;

std::atomic<bool> g_stop{false};
extern "C" void on_record_signal(int) { g_stop = true; }

constexpr const char* kHeader =
    "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status";

// A CSV file written by whole rows: the DDS callbacks append to a pending buffer, and every flush
// hands the file all of it in one unbuffered write. A recorder killed at any moment therefore
// leaves whole rows (at most the last 20 ms of them missing), never half a row that a buffer
// filled up to between two flushes.
class RowFile {
 public:
  RowFile(const std::string& path, const char* header) : path_(path) {
    out_.rdbuf()->pubsetbuf(nullptr, 0);  // before open: each write() below is one system call
    out_.open(path);
    if (!out_) throw std::runtime_error("cannot write " + path);
    pending_ = std::string(header) + "\n";
    flush();
  }
  void append(const std::string& row) {
    pending_ += row;
    pending_ += '\n';
  }
  void flush() {
    if (pending_.empty()) return;
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    pending_.clear();
    if (!out_) throw std::runtime_error("write failed: " + path_);
  }

 private:
  std::string path_;
  std::ofstream out_;
  std::string pending_;
};

int run_record(int argc, char** argv) {
  std::string out_file, fixes_file;
  v2vlp::app::DdsOptions dds;
  po::options_description opts(
      "v2vlp record --out FILE.csv [options]\n"
      "Writes every v2vlp/relative_pose sample received as one CSV row:\n"
      "  " + std::string(kHeader) + "\n"
      "until SIGINT/SIGTERM or --until-idle. With --fixes, also every v2vlp/absolute_pose (a vehicle's\n"
      "own position from fixed lights) into a second file:\n"
      "  " + std::string(v2vlp::app::kFixesCsvHeader) + "\n\nOptions");
  opts.add_options()
      ("help,h", "show this help")
      ("out", po::value(&out_file)->required(), "the CSV file to write")
      ("fixes", po::value(&fixes_file), "also write the absolute poses (fixes.csv) to this file")
      ("until-idle", po::value<double>(), "exit after this many seconds without a sample [s]")
      ("first-sample-timeout", po::value<double>(),
       "with --until-idle: before the first sample, wait this long instead (default: the --until-idle "
       "time, counted from the start) [s]");
  v2vlp::app::add_dds_options(opts, dds);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm)) return *done;
  dds.validate();
  std::optional<double> until_idle, first_timeout;
  if (vm.count("until-idle")) {
    until_idle = vm["until-idle"].as<double>();
    if (!(std::isfinite(*until_idle) && *until_idle > 0.0)) throw std::invalid_argument("--until-idle must be > 0");
    first_timeout = until_idle;
  }
  if (vm.count("first-sample-timeout")) {
    if (!until_idle) throw std::invalid_argument("--first-sample-timeout needs --until-idle");
    first_timeout = vm["first-sample-timeout"].as<double>();
    if (!(std::isfinite(*first_timeout) && *first_timeout > 0.0))
      throw std::invalid_argument("--first-sample-timeout must be > 0");
  }

  RowFile out(out_file, kHeader);
  std::optional<RowFile> fixes_out;
  if (!fixes_file.empty()) fixes_out.emplace(fixes_file, v2vlp::app::kFixesCsvHeader);

  std::signal(SIGINT, on_record_signal);
  std::signal(SIGTERM, on_record_signal);
  dds.load_profiles();
  using clock = std::chrono::steady_clock;
  std::mutex mutex;  // the callback runs on a DDS thread
  auto last_sample = clock::now();
  std::uint64_t rows = 0, fix_rows = 0;
  const auto participant = dds.make_participant();
  {
    using v2vlp::io::format_double;
    vp::RelativePoseSubscription subscription(participant->get(), [&](const v2vlp::msg::RelativePose& p) {
      const std::string row = format_double(p.time_s()) + ',' + std::to_string(p.ego_station_id()) + ',' +
                              std::to_string(p.neighbour_station_id()) + ',' + format_double(p.x_forward_m()) +
                              ',' + format_double(p.y_left_m()) + ',' + format_double(p.relative_heading_deg()) +
                              ',' + format_double(p.range_m()) + ',' + p.method().to_string() + ',' + p.status().to_string();
      std::lock_guard<std::mutex> lock(mutex);
      out.append(row);
      ++rows;
      last_sample = clock::now();
    });
    std::optional<vp::AbsolutePoseSubscription> fixes;
    if (fixes_out)
      fixes.emplace(participant->get(), [&](const v2vlp::msg::AbsolutePose& p) {
        const std::string row = v2vlp::app::fixes_csv_row(p);
        std::lock_guard<std::mutex> lock(mutex);
        fixes_out->append(row);
        ++fix_rows;
        last_sample = clock::now();
      });
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      std::lock_guard<std::mutex> lock(mutex);
      out.flush();  // a killed recorder keeps what it received
      if (fixes_out) fixes_out->flush();
      // Until the first sample the idle time counts from the start, against its own timeout: the
      // publishers may take a while to start, and then the stream's own gaps matter.
      const double limit = rows + fix_rows == 0 ? first_timeout.value_or(0.0) : until_idle.value_or(0.0);
      if (until_idle && clock::now() - last_sample > std::chrono::duration<double>(limit)) break;
    }
  }
  out.flush();
  if (fixes_out) fixes_out->flush();
  std::cerr << "v2vlp record: " << rows << " relative poses written to " << out_file;
  if (fixes_out) std::cerr << ", " << fix_rows << " absolute poses to " << fixes_file;
  std::cerr << "\n";
  return 0;
}

}  // namespace

V2VLP_COMMAND("record", "write every relative pose received to a CSV file", run_record);
