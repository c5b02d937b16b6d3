// Latency of the localization path over real Fast DDS transports, beside a plain Fast DDS
// ping-pong measured in the same run:
//
//   ours:      the vehicle publishes a photodiode sample -> LocalizationService (frame matcher,
//              two-sample and windowed estimators, the service's defaults) publishes a
//              RelativePose -> the vehicle receives it: one round trip plus the service's work.
//   ping-pong: the vehicle publishes the same PhotodiodeSample on a ping topic -> an echo on the
//              localizer's participant writes it back on a pong topic -> the vehicle receives it:
//              one round trip and nothing else. Same two participants, same type and size, same
//              QoS each way (ping: the photodiode profiles, best effort; pong: the relative pose
//              profiles, reliable), so the ratio of the two is the service's own cost.
//
// Both participants live in this process with Fast DDS's intraprocess delivery switched off, so
// that every sample really goes through the participant's single transport (shared memory, or
// UDPv4 on 127.0.0.1): with it on (Fast DDS's default), same-process participants hand samples
// over directly and the transport is never touched. Data sharing (the other bypass) needs an
// unkeyed topic; every v2vlp topic, and so the ping-pong, is keyed.
//
// Pace: one sample per --period-us, and never before the previous one's response arrived (or
// timed out), so the writers never queue. The two paths alternate in blocks of --block samples
// (50 ms by default), so that a change of load on the machine meets both; not sample by sample,
// which ran each ping right after the service's work and made the baseline slower than alone
// (ours/ping-pong below one). The first --warmup samples of each path are left out (the window
// estimator needs a full window; Fast DDS its first allocations).
//
// The rig (rotation_scenario.hpp): the ego vehicle turns back and forth about its front mount,
// where its one LED and one photodiode sit, facing a still neighbour 8 m away. Every sample then
// pairs with an earlier one for the two-sample estimator (rx rotation), whose pose carries the
// sample's own time: that pose is the response. The windowed estimator fits once per 0.1 s of
// sample time, on the sample after the instant it estimates; the service writes its poses only
// after every estimator ran, so those samples' latency includes the fit. The estimators' own
// time is measured apart, on the same samples without DDS (estimator_times_us).
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rotation_scenario.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/participants/localization_service.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/publishers.hpp"
#include "v2vlp/participants/subscribers.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp/participants/window_pose_estimator.hpp"
#include "v2vlp_types.h"

namespace {

using namespace v2vlp;
namespace vp = v2vlp::participants;
namespace dds = eprosima::fastdds::dds;
namespace po = boost::program_options;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Options {
  int samples = 10000;
  int warmup = 500;
  int period_us = 1000;
  int block = 50;
  int domain = 0;
  std::string transports = "shm,udp";
  std::optional<std::string> profiles;
  std::optional<std::string> json;
  bool intraprocess = false;
};

constexpr std::uint32_t kEgo = 1, kNeighbour = 2;
constexpr double kSamplePeriodS = 0.01;  // 100 Hz readings, as the window estimator's defaults assume
// Beacons go out this much sample time ahead of the samples, so that the beacon that closes a
// sample's bracket arrived long before it: the sample is matched on arrival, never held back.
constexpr double kBeaconLeadS = 0.2;
// A response later than this is counted as lost (none are expected: loopback, paced writes).
constexpr auto kResponseTimeout = 200ms;
constexpr auto kMatchTimeout = 20s;

// ---------------------------------------------------------------------------------------------
// Participants with exactly one transport.

enum class Transport { shm, udp };
const char* to_string(Transport t) { return t == Transport::shm ? "shm" : "udp"; }

// The v2vlp participant profile with its transports replaced by one, so that nothing else can
// carry the samples. UDPv4 is held to 127.0.0.1 (discovery included): loopback, not eth0.
class TransportParticipant {
 public:
  TransportParticipant(int domain, Transport transport, const std::string& name) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(vp::profile::participant, qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(std::string("participant profile ") + vp::profile::participant + " not loaded");
    qos.name(name);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    if (transport == Transport::shm) {
      qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    } else {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList = {"127.0.0.1"};
      qos.transport().user_transports.push_back(udp);
    }
    vp::register_types();  // before the participant's threads start
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain), qos);
    if (!participant_) throw std::runtime_error("create participant " + name + " (" + to_string(transport) + ")");
  }
  ~TransportParticipant() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  TransportParticipant(const TransportParticipant&) = delete;
  TransportParticipant& operator=(const TransportParticipant&) = delete;
  dds::DomainParticipant& get() const { return *participant_; }

 private:
  dds::DomainParticipant* participant_ = nullptr;
};

// Must run before the participants are created: Fast DDS decides at matching time.
void set_intraprocess_delivery(bool on) {
  eprosima::fastrtps::LibrarySettingsAttributes settings =
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings();
  settings.intraprocess_delivery = on ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

// ---------------------------------------------------------------------------------------------
// The baseline's endpoints: a writer on one topic, a reader on another, both PhotodiodeSample.

class SampleLink {
 public:
  using Handler = std::function<void(SampleLink& self, const msg::PhotodiodeSample& sample)>;
  SampleLink(dds::DomainParticipant& participant, const std::string& out_topic, const std::string& writer_profile,
             const std::string& in_topic, const std::string& reader_profile, Handler handler)
      : topics_(vp::Topics::attach(participant)), participant_(participant), listener_(*this), handler_(std::move(handler)) {
    try {
      // The type as the v2vlp topics registered it (kept registered by topics_).
      const std::string type = topics_->photodiode().get_type_name();
      out_ = participant.create_topic(out_topic, type, dds::TOPIC_QOS_DEFAULT);
      in_ = participant.create_topic(in_topic, type, dds::TOPIC_QOS_DEFAULT);
      if (!out_ || !in_) throw std::runtime_error("create topics " + out_topic + ", " + in_topic);
      publisher_ = participant.create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      if (!publisher_ || !subscriber_) throw std::runtime_error("create publisher/subscriber for " + out_topic);
      dds::DataWriterQos wq;
      dds::DataReaderQos rq;
      if (publisher_->get_datawriter_qos_from_profile(writer_profile, wq) != ReturnCode_t::RETCODE_OK ||
          subscriber_->get_datareader_qos_from_profile(reader_profile, rq) != ReturnCode_t::RETCODE_OK)
        throw std::runtime_error("profiles " + writer_profile + " / " + reader_profile + " not loaded");
      writer_ = publisher_->create_datawriter(out_, wq);
      reader_ = subscriber_->create_datareader(in_, rq, &listener_);
      if (!writer_ || !reader_) throw std::runtime_error("create writer/reader on " + out_topic + " / " + in_topic);
    } catch (...) {
      release();
      throw;
    }
  }
  ~SampleLink() { release(); }
  SampleLink(const SampleLink&) = delete;
  SampleLink& operator=(const SampleLink&) = delete;

  bool write(msg::PhotodiodeSample sample) { return writer_->write(&sample); }
  bool matched() const {
    dds::PublicationMatchedStatus w;
    dds::SubscriptionMatchedStatus r;
    writer_->get_publication_matched_status(w);
    reader_->get_subscription_matched_status(r);
    return w.current_count >= 1 && r.current_count >= 1;
  }

 private:
  class Listener : public dds::DataReaderListener {
   public:
    explicit Listener(SampleLink& owner) : owner_(owner) {}
    void on_data_available(dds::DataReader* reader) override {
      msg::PhotodiodeSample sample;
      dds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) owner_.handler_(owner_, sample);
    }

   private:
    SampleLink& owner_;
  };

  void release() noexcept {
    if (reader_) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
    if (writer_) publisher_->delete_datawriter(writer_);
    if (subscriber_) participant_.delete_subscriber(subscriber_);
    if (publisher_) participant_.delete_publisher(publisher_);
    if (in_) participant_.delete_topic(in_);
    if (out_) participant_.delete_topic(out_);
    reader_ = nullptr;
    writer_ = nullptr;
    subscriber_ = nullptr;
    publisher_ = nullptr;
    in_ = out_ = nullptr;
  }

  std::shared_ptr<vp::Topics> topics_;
  dds::DomainParticipant& participant_;
  Listener listener_;
  Handler handler_;
  dds::Topic* out_ = nullptr;
  dds::Topic* in_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

// ---------------------------------------------------------------------------------------------
// Measurement helpers.

// The one response the main thread waits for, by key (the sample's time_s). The arrival time is
// taken by the DDS thread that delivers it, so the main thread's wake-up is not measured.
class Awaiter {
 public:
  void expect(double key) {
    std::lock_guard<std::mutex> lock(mutex_);
    key_ = key;
    arrived_.reset();
  }
  void offer(double key, Clock::time_point at) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (arrived_ || key != key_) return;  // a late or secondary response: not the one awaited
    arrived_ = at;
    cv_.notify_one();
  }
  std::optional<Clock::time_point> wait(Clock::duration timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return arrived_.has_value(); });
    return arrived_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  double key_ = std::nan("");
  std::optional<Clock::time_point> arrived_;
};

double to_us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

struct Summary {
  std::size_t n = 0;
  double p50 = 0, p99 = 0, max = 0;
};
// Nearest-rank percentiles.
Summary summarise(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double p) { return v[static_cast<std::size_t>(std::max(1.0, std::ceil(p * v.size()))) - 1]; };
  s.p50 = rank(0.50);
  s.p99 = rank(0.99);
  s.max = v.back();
  return s;
}

struct TransportResult {
  Transport transport;
  std::vector<double> ours_us, pingpong_us;
  std::vector<double> ours_fit_us, ours_no_fit_us;   // ours split: samples that ran a window fit or not
  std::uint64_t ours_lost = 0, pingpong_lost = 0;
  vp::ServiceStats service;
  std::uint64_t beacons_sent = 0, samples_sent = 0;
};

// The rig: ego 1 at the origin facing east, turning +-12 deg at 12 deg/s about its front mount
// (reversing every 2 s, on beacon instants, so that the beacons' linear interpolation is exact);
// neighbour 2 still, facing it 8 m from the ego's mount.
test::Scenario rotation_rig(double duration_s) {
  test::Scenario s;
  test::RotatingVehicle ego, neighbour;
  ego.config = test::front_sensor_vehicle(kEgo);
  neighbour.config = test::front_sensor_vehicle(kNeighbour);
  ego.pivot_world = {0.0, 0.0};
  neighbour.pivot_world = {8.0, 0.0};
  ego.yaw0 = heading_deg_to_yaw(90.0);
  neighbour.yaw0 = heading_deg_to_yaw(270.0);
  const double rate = deg_to_rad(12.0);
  ego.turns.push_back({0.0, 1.0, rate});
  for (double t = 1.0, sign = -1.0; t < duration_s; t += 2.0, sign = -sign) ego.turns.push_back({t, t + 2.0, sign * rate});
  s.vehicles = {ego, neighbour};
  s.duration_s = duration_s;
  s.sample_period_s = kSamplePeriodS;
  return s;
}

// What the vehicle sends: every beacon of both vehicles, the ego's photodiode samples.
struct Rig {
  VehicleConfig ego;
  std::vector<vp::BeaconData> beacons;
  std::vector<vp::PhotodiodeData> samples;
};
Rig make_rig(std::size_t samples_needed) {
  const test::Scenario scenario = rotation_rig((static_cast<double>(samples_needed) + 10.0) * kSamplePeriodS);
  Rig rig{scenario.vehicles[0].config, scenario.beacons(), {}};
  for (const auto& s : scenario.samples())
    if (s.rx_station_id == kEgo) rig.samples.push_back(s);
  if (rig.samples.size() < samples_needed)
    throw std::logic_error("the rig yields " + std::to_string(rig.samples.size()) + " samples, fewer than " +
                           std::to_string(samples_needed));
  return rig;
}

// The estimators' own time per sample, without DDS: the rig's input in the benchmark's order
// through a frame matcher and the service's default estimators (two-sample, then window), each
// add() timed. Not timed inside the service: that needs make_estimator, and a service with its
// own estimator leaves its misbehaviour detector without the window fits, no longer the default.
std::vector<double> estimator_times_us(const Rig& rig, const Options& o) {
  vp::FrameMatcher matcher(rig.ego, {}, [](const std::string&) {});
  std::vector<std::unique_ptr<vp::PoseEstimator>> list;
  list.push_back(std::make_unique<vp::TwoSampleEstimator>());
  list.push_back(std::make_unique<vp::WindowPoseEstimator>(rig.ego));
  vp::CompositeEstimator estimator(std::move(list));
  std::vector<double> out;
  std::size_t b = 0;
  const std::size_t n = static_cast<std::size_t>(o.warmup + o.samples);
  for (std::size_t k = 0; k < n; ++k) {
    const vp::PhotodiodeData& s = rig.samples[k];
    for (; b < rig.beacons.size() && rig.beacons[b].time_s <= s.time_s + kBeaconLeadS + 1e-9; ++b)
      for (const auto& m : matcher.add_beacon(rig.beacons[b])) estimator.add(m);
    for (const auto& m : matcher.add_sample(s)) {
      const auto start = Clock::now();
      estimator.add(m);
      const auto took = Clock::now() - start;
      if (k >= static_cast<std::size_t>(o.warmup)) out.push_back(to_us(took));
    }
  }
  return out;
}

template <class F>
bool wait_until(F done, Clock::duration timeout) {
  const auto end = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

TransportResult run_transport(Transport transport, const Rig& rig, const Options& o) {
  TransportResult result;
  result.transport = transport;
  const std::vector<vp::BeaconData>& beacons = rig.beacons;
  const std::vector<vp::PhotodiodeData>& samples = rig.samples;

  TransportParticipant vehicle(o.domain, transport, "v2vlp_bench_vehicle");
  TransportParticipant localizer(o.domain, transport, "v2vlp_bench_localizer");

  // The localizer: the service as an application attaches it, with its default options but for
  // the beacon filter: the rig sends the neighbour's beacons ahead of its first sample (which
  // that filter would drop), and with two vehicles it has nothing else to drop.
  vp::LocalizationServiceOptions options;
  options.filter_beacons_by_light = false;
  vp::LocalizationService service(localizer.get(), rig.ego, options);
  SampleLink echo(localizer.get(), "v2vlp_bench/pong", vp::profile::relative_pose_writer, "v2vlp_bench/ping",
                  vp::profile::photodiode_reader,
                  [](SampleLink& self, const msg::PhotodiodeSample& s) { self.write(s); });

  // The vehicle: beacons, samples, the poses coming back; the baseline's ping.
  vp::BeaconPublisher beacon_writer(vehicle.get());
  vp::PhotodiodePublisher sample_writer(vehicle.get());
  Awaiter pose_wait, pong_wait;
  vp::RelativePoseSubscription poses(vehicle.get(), [&](const msg::RelativePose& p) {
    const auto at = Clock::now();
    pose_wait.offer(p.time_s(), at);
  });
  SampleLink ping(vehicle.get(), "v2vlp_bench/ping", vp::profile::photodiode_writer, "v2vlp_bench/pong",
                  vp::profile::relative_pose_reader, [&](SampleLink&, const msg::PhotodiodeSample& s) {
                    const auto at = Clock::now();
                    pong_wait.offer(s.time_s(), at);
                  });

  // Both ends of every link: a best-effort reader drops what arrives before it knows the writer.
  if (!wait_until([&] { return beacon_writer.matched_readers() >= 1 && sample_writer.matched_readers() >= 1 &&
                               service.matched_beacon_writers() >= 1 && service.matched_photodiode_writers() >= 1 &&
                               poses.matched_writers() >= 1 && ping.matched() && echo.matched(); },
                  kMatchTimeout))
    throw std::runtime_error(std::string("discovery over ") + to_string(transport) + " did not complete in 20 s");

  std::size_t next_beacon = 0;
  auto send_beacons_until = [&](double t) {
    while (next_beacon < beacons.size() && beacons[next_beacon].time_s <= t + 1e-9) {
      beacon_writer.publish(beacons[next_beacon++]);
      ++result.beacons_sent;
    }
  };
  send_beacons_until(samples.front().time_s + kBeaconLeadS);
  if (!wait_until([&] { return service.stats().input.beacons_received >= result.beacons_sent; }, kMatchTimeout))
    throw std::runtime_error("the first beacons did not reach the service");

  const auto period = std::chrono::microseconds(o.period_us);
  auto next_tick = Clock::now();
  auto pace = [&] {
    // The next tick, but never a burst to catch up after a slow response.
    next_tick = std::max(next_tick + period, Clock::now());
    std::this_thread::sleep_until(next_tick);
  };

  std::size_t k_ours = 0;
  auto ours_step = [&](bool measured) {
    const vp::PhotodiodeData& s = samples[k_ours++];
    const std::uint64_t updates_before = service.stats().estimator.updates;
    pace();
    pose_wait.expect(s.time_s);
    const auto sent = Clock::now();
    sample_writer.publish(s);
    ++result.samples_sent;
    const auto arrived = pose_wait.wait(kResponseTimeout);
    if (measured) {
      if (!arrived) {
        ++result.ours_lost;
      } else {
        const double us = to_us(*arrived - sent);
        result.ours_us.push_back(us);
        // The service wrote the pose after all its estimators ran on the sample: by now the
        // window's update count is final for it.
        const bool fitted = service.stats().estimator.updates > updates_before;
        (fitted ? result.ours_fit_us : result.ours_no_fit_us).push_back(us);
      }
    }
    if (k_ours < samples.size()) send_beacons_until(samples[k_ours].time_s + kBeaconLeadS);
  };
  int k_ping = 0;
  auto ping_step = [&](bool measured) {
    msg::PhotodiodeSample m;
    m.rx_station_id(kEgo);
    m.tx_station_id(kNeighbour);
    m.time_s(static_cast<double>(++k_ping));
    m.rss_w(1e-9);
    pace();
    pong_wait.expect(m.time_s());
    const auto sent = Clock::now();
    ping.write(m);
    const auto arrived = pong_wait.wait(kResponseTimeout);
    if (!measured) return;
    if (!arrived) ++result.pingpong_lost;
    else result.pingpong_us.push_back(to_us(*arrived - sent));
  };

  for (int i = 0; i < o.warmup; ++i) ours_step(false);
  for (int i = 0; i < o.warmup; ++i) ping_step(false);
  for (int done = 0; done < o.samples;) {
    const int n = std::min(o.block, o.samples - done);
    for (int i = 0; i < n; ++i) ours_step(true);
    for (int i = 0; i < n; ++i) ping_step(true);
    done += n;
  }
  // Let the last poses land before the service's counters are read.
  std::this_thread::sleep_for(50ms);
  result.service = service.stats();
  return result;
}

// ---------------------------------------------------------------------------------------------
// Report.

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void print_row(std::ostream& out, const std::string& transport, const std::string& what, const Summary& s) {
  out << std::left << std::setw(5) << transport << std::setw(44) << what << std::right << std::setw(7) << s.n
      << std::fixed << std::setprecision(1) << std::setw(10) << s.p50 << std::setw(10) << s.p99 << std::setw(10) << s.max
      << '\n';
}

void report(const std::vector<TransportResult>& results, const Summary& estimators, const Options& o,
            std::ostream& out) {
  out << "v2vlp latency: photodiode sample published -> RelativePose received, against a ping-pong of the\n"
         "same sample; "
      << o.samples << " samples per path after " << o.warmup << " warm-up, one per " << o.period_us
      << " us, two participants in one process, intraprocess delivery " << (o.intraprocess ? "ON" : "off") << "\n"
      << "machine: " << std::thread::hardware_concurrency() << " cores, " << cpu_model() << "\n\n";
  out << std::left << std::setw(5) << "" << std::setw(44) << "path" << std::right << std::setw(7) << "n"
      << std::setw(10) << "p50_us" << std::setw(10) << "p99_us" << std::setw(10) << "max_us" << '\n';
  for (const auto& r : results) {
    const std::string t = to_string(r.transport);
    const Summary ours = summarise(r.ours_us), pp = summarise(r.pingpong_us);
    print_row(out, t, "sample -> RelativePose (ours)", ours);
    print_row(out, t, "ping-pong, same sample and QoS", pp);
    out << std::left << std::setw(5) << t << std::setw(44) << "ratio ours / ping-pong" << std::right << std::setw(7) << ""
        << std::fixed << std::setprecision(2) << std::setw(10) << ours.p50 / pp.p50 << std::setw(10) << ours.p99 / pp.p99
        << '\n';
    print_row(out, t, "  ours, samples without a window fit", summarise(r.ours_no_fit_us));
    print_row(out, t, "  ours, samples with a window fit", summarise(r.ours_fit_us));
    const auto& st = r.service;
    out << "      lost: ours " << r.ours_lost << ", ping-pong " << r.pingpong_lost << "; service: " << st.poses_published
        << " poses, " << st.estimator.fits << " window fits, " << st.estimator.solved << " solved, "
        << st.input.rejected_total() << " inputs rejected\n"
        << "      window fits: " << st.estimator.fits << " (poor fit " << st.estimator.poor_fit << ", uncertain "
        << st.estimator.uncertain << ", not converged " << st.estimator.not_converged << ", degenerate "
        << st.estimator.degenerate << ", too few readings " << st.estimator.too_few_readings << ")\n"
        << "      misbehaviour: " << st.misbehaviour.flagged << " flagged, " << st.misbehaviour.poses_withheld
        << " poses and " << st.misbehaviour.samples_withheld << " samples withheld\n";
    if (st.input.samples_received != r.samples_sent || st.input.beacons_received != r.beacons_sent)
      out << "      WARNING: the service received " << st.input.samples_received << " samples and "
          << st.input.beacons_received << " beacons, " << r.samples_sent << " and " << r.beacons_sent
          << " were sent: another participant on domain " << o.domain << "? (--domain)\n";
  }
  print_row(out, "", "estimators' add() alone, same rig, no DDS", estimators);
}

void write_json(const std::vector<TransportResult>& results, const Summary& estimators, const Options& o,
                const std::string& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  auto summary = [&](const Summary& s) {
    std::ostringstream j;
    j << std::setprecision(6) << "{\"n\":" << s.n << ",\"p50_us\":" << s.p50 << ",\"p99_us\":" << s.p99
      << ",\"max_us\":" << s.max << "}";
    return j.str();
  };
  out << "{\"samples\":" << o.samples << ",\"warmup\":" << o.warmup << ",\"period_us\":" << o.period_us
      << ",\"intraprocess\":" << (o.intraprocess ? "true" : "false") << ",\"cores\":" << std::thread::hardware_concurrency()
      << ",\"cpu\":\"" << cpu_model() << "\",\"estimators_without_dds\":" << summary(estimators)
      << ",\"transports\":[";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const Summary ours = summarise(r.ours_us), pp = summarise(r.pingpong_us);
    out << (i ? "," : "") << "{\"transport\":\"" << to_string(r.transport) << "\",\"ours\":" << summary(ours)
        << ",\"pingpong\":" << summary(pp) << ",\"ratio_p50\":" << ours.p50 / pp.p50 << ",\"ratio_p99\":" << ours.p99 / pp.p99
        << ",\"ours_no_window_fit\":"
        << summary(summarise(r.ours_no_fit_us)) << ",\"ours_window_fit\":" << summary(summarise(r.ours_fit_us))
        << ",\"ours_lost\":" << r.ours_lost << ",\"pingpong_lost\":" << r.pingpong_lost << "}";
  }
  out << "]}\n";
}

std::vector<Transport> parse_transports(const std::string& list) {
  std::vector<Transport> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (item == "shm") out.push_back(Transport::shm);
    else if (item == "udp") out.push_back(Transport::udp);
    else throw po::error("--transports: unknown transport \"" + item + "\" (shm, udp)");
  }
  if (out.empty()) throw po::error("--transports is empty");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description opts(
      "v2vlp_bench_latency: photodiode sample -> RelativePose latency over Fast DDS shared memory and UDPv4\n"
      "loopback, beside a ping-pong of the same sample in the same run. Options");
  opts.add_options()("help,h", "this help")(
      "samples", po::value(&o.samples)->default_value(o.samples), "measured samples per transport and path")(
      "warmup", po::value(&o.warmup)->default_value(o.warmup), "samples per path left out first")(
      "period-us", po::value(&o.period_us)->default_value(o.period_us),
      "one sample per this many microseconds (and never before the previous response)")(
      "block", po::value(&o.block)->default_value(o.block), "the two paths alternate in blocks of this many samples")(
      "transports", po::value(&o.transports)->default_value(o.transports), "comma-separated: shm, udp")(
      "domain", po::value(&o.domain)->default_value(o.domain), "DDS domain id, 0..232 (keep it to this benchmark)")(
      "profiles", po::value<std::string>()->notifier([&](const std::string& f) { o.profiles = f; }),
      "QoS profiles XML (default: FASTRTPS_DEFAULT_PROFILES_FILE, else the installed one)")(
      "json", po::value<std::string>()->notifier([&](const std::string& f) { o.json = f; }), "also write the figures here")(
      "intraprocess", po::bool_switch(&o.intraprocess),
      "leave Fast DDS's intraprocess delivery on (it bypasses the transport; for comparison only)");
  std::vector<Transport> transports;
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    if (vm.count("help")) {
      std::cout << opts << '\n';
      return 0;
    }
    po::notify(vm);
    if (o.samples < 1 || o.warmup < 0 || o.period_us < 0 || o.block < 1) throw po::error("counts must be positive");
    if (o.domain < 0 || o.domain > 232) throw po::error("--domain outside 0..232");
    transports = parse_transports(o.transports);
  } catch (const po::error& e) {
    std::cerr << "v2vlp_bench_latency: " << e.what() << "\n" << opts << '\n';
    return 2;
  }
  try {
    vp::load_profiles(o.profiles);
    set_intraprocess_delivery(o.intraprocess);
    const Rig rig = make_rig(static_cast<std::size_t>(o.warmup + o.samples));
    const Summary estimators = summarise(estimator_times_us(rig, o));
    std::vector<TransportResult> results;
    for (Transport t : transports) {
      std::cerr << "v2vlp_bench_latency: " << to_string(t) << "...\n";
      results.push_back(run_transport(t, rig, o));
    }
    report(results, estimators, o, std::cout);
    if (o.json) write_json(results, estimators, o, *o.json);
  } catch (const std::exception& e) {
    std::cerr << "v2vlp_bench_latency: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
