#include "v2vlp/participants/localization_service.hpp"

#include <atomic>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <stdexcept>

#include "v2vlp/participants/rx_station_filter.hpp"
#include "v2vlp/participants/topics.hpp"
#include "v2vlp/participants/wire.hpp"
#include "v2vlp_typesPubSubTypes.h"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

class LocalizationService::Listener : public dds::DataReaderListener {
 public:
  enum class Kind { beacon, sample };
  Listener(LocalizationService& owner, Kind kind) : owner_(owner), kind_(kind) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    if (kind_ == Kind::beacon) {
      msg::Beacon m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          owner_.handle_beacon(from_msg(m));
        } else if (info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE ||
                   info.instance_state == dds::NOT_ALIVE_NO_WRITERS_INSTANCE_STATE) {
          owner_.handle_beacon_end(info.instance_handle);  // the vehicle left, or its last writer
        }
      }
    } else {
      msg::PhotodiodeSample m;
      while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) owner_.handle_sample(from_msg(m));
    }
  }
  void on_requested_incompatible_qos(dds::DataReader* reader, const dds::RequestedIncompatibleQosStatus& s) override {
    // Once per reader: a writer whose QoS does not match delivers nothing, which is worth a line.
    if (!warned_.exchange(true) && owner_.log_)
      owner_.log_("v2vlp: localization service " + std::to_string(owner_.station_id_) + ": reader of " +
                  reader->get_topicdescription()->get_name() + " is incompatible with a writer's QoS (policy id " +
                  std::to_string(s.last_policy_id) + "); that writer's samples are not received");
  }

 private:
  LocalizationService& owner_;
  Kind kind_;
  std::atomic<bool> warned_{false};
};

namespace {
// observe: called with every window fit, before the application's own on_fit.
std::unique_ptr<PoseEstimator> make_estimator(const LocalizationServiceOptions& options, const VehicleConfig& ego,
                                              std::function<void(const WindowFitReport&)> observe) {
  if (options.make_estimator) {
    auto e = options.make_estimator();
    if (!e) throw std::invalid_argument("LocalizationServiceOptions.make_estimator returned no estimator");
    return e;
  }
  std::vector<std::unique_ptr<PoseEstimator>> list;
  for (const auto& name : options.estimators) {
    if (name == "two_sample")
      list.push_back(std::make_unique<TwoSampleEstimator>(options.two_sample));
    else if (name == "window") {
      WindowPoseEstimatorOptions window = options.window;
      window.on_fit = [observe, app = options.window.on_fit](const WindowFitReport& r) {
        observe(r);
        if (app) app(r);
      };
      list.push_back(std::make_unique<WindowPoseEstimator>(ego, window));
    }
    else
      throw std::invalid_argument("LocalizationServiceOptions.estimators: unknown estimator \"" + name +
                                  "\" (known: two_sample, window)");
  }
  if (list.empty()) throw std::invalid_argument("LocalizationServiceOptions.estimators is empty");
  if (list.size() == 1) return std::move(list.front());
  return std::make_unique<CompositeEstimator>(std::move(list));
}

dds::DataReaderQos reader_qos(dds::Subscriber& subscriber, const std::string& profile, const std::string& what) {
  dds::DataReaderQos qos;
  if (subscriber.get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(what + ": no such data_reader profile loaded (load the v2vlp QoS profiles first)");
  return qos;
}

std::atomic<unsigned> filter_counter{0};

// A content-filtered view of `topic` for one service, named `topic`/`tag`#n: the name is unique
// per service, since two services on one participant each need their own filter. Throws naming
// the topic when Fast DDS refuses it (e.g. the filter class is not registered on the participant).
dds::ContentFilteredTopic* create_filtered_topic(dds::DomainParticipant& participant, dds::Topic& topic,
                                                 const std::string& tag, const char* expression,
                                                 const std::vector<std::string>& parameters,
                                                 const char* filter_class) {
  const std::string name = topic.get_name() + "/" + tag + "#" + std::to_string(filter_counter.fetch_add(1));
  dds::ContentFilteredTopic* filtered =
      participant.create_contentfilteredtopic(name, &topic, expression, parameters, filter_class);
  if (!filtered) throw std::runtime_error("create content filtered topic " + name);
  return filtered;
}
}  // namespace

LocalizationService::LocalizationService(dds::DomainParticipant& participant, const VehicleConfig& ego,
                                         LocalizationServiceOptions options)
    : station_id_(ego.station_id),
      log_(options.log),
      matcher_(ego, options.matcher, options.log),
      misbehaviour_(ego.station_id, options.misbehaviour),
      // Called inside estimator_->add(), with mutex_ held.
      estimator_(make_estimator(options, ego, [this](const WindowFitReport& r) { misbehaviour_.add_fit(r); })),
      lights_(!options.fixed_lights.empty() && ego.roof
                  ? std::make_unique<FixedLightTracker>(ego, options.fixed_lights, options.fixed_light)
                  : nullptr),
      topics_(Topics::attach(participant)),
      participant_(participant) {
  try {
    pose_writer_ = std::make_unique<detail::WriterEndpoint>(participant, detail::WriterEndpoint::Kind::relative_pose,
                                                            options.relative_pose_writer_profile);
    if (lights_)
      absolute_writer_ = std::make_unique<detail::WriterEndpoint>(
          participant, detail::WriterEndpoint::Kind::absolute_pose, options.absolute_pose_writer_profile);
    subscriber_ = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!subscriber_) throw std::runtime_error("create subscriber for the localization service");

    beacon_listener_ = std::make_unique<Listener>(*this, Listener::Kind::beacon);
    sample_listener_ = std::make_unique<Listener>(*this, Listener::Kind::sample);

    // The receiver filter's class is registered on the participant by Topics::attach, the beacon
    // filter's (one per service: it holds the service's neighbours) by BeaconStationFilter.
    dds::TopicDescription* sample_topic = &topics_->photodiode();
    if (options.filter_by_receiver) {
      filtered_ = create_filtered_topic(participant, topics_->photodiode(), "rx" + std::to_string(station_id_),
                                        kRxStationFilterExpression, {std::to_string(station_id_)},
                                        kRxStationFilterClass);
      sample_topic = filtered_;
    }
    dds::TopicDescription* beacon_topic = &topics_->beacon();
    if (options.filter_beacons_by_light) {
      beacon_filter_ = std::make_unique<BeaconStationFilter>(participant, station_id_, options.beacon_filter);
      beacon_filtered_ = create_filtered_topic(participant, topics_->beacon(), "seen" + std::to_string(station_id_),
                                               kBeaconStationFilterExpression, {},
                                               beacon_filter_->class_name().c_str());
      beacon_topic = beacon_filtered_;
    }
    const std::string what_sample =
        std::string("create data reader ") + kPhotodiodeTopic + " (profile " + options.photodiode_reader_profile + ")";
    const std::string what_beacon =
        std::string("create data reader ") + kBeaconTopic + " (profile " + options.beacon_reader_profile + ")";
    const auto sample_qos = reader_qos(*subscriber_, options.photodiode_reader_profile, what_sample);
    const auto beacon_qos = reader_qos(*subscriber_, options.beacon_reader_profile, what_beacon);
    // Beacons first: samples are matched against them.
    beacon_reader_ = subscriber_->create_datareader(beacon_topic, beacon_qos, beacon_listener_.get());
    if (!beacon_reader_) throw std::runtime_error(what_beacon);
    sample_reader_ = subscriber_->create_datareader(sample_topic, sample_qos, sample_listener_.get());
    if (!sample_reader_) throw std::runtime_error(what_sample);
  } catch (...) {
    release();
    throw;
  }
}

void LocalizationService::release() noexcept {
  // Listeners off first, so that no callback starts on a half-destroyed service.
  for (auto** reader : {&sample_reader_, &beacon_reader_}) {
    if (*reader) {
      (*reader)->set_listener(nullptr);
      subscriber_->delete_datareader(*reader);
      *reader = nullptr;
    }
  }
  if (filtered_) participant_.delete_contentfilteredtopic(filtered_);
  filtered_ = nullptr;
  if (beacon_filtered_) participant_.delete_contentfilteredtopic(beacon_filtered_);
  beacon_filtered_ = nullptr;
  beacon_filter_.reset();
  if (subscriber_) participant_.delete_subscriber(subscriber_);
  subscriber_ = nullptr;
  pose_writer_.reset();
  absolute_writer_.reset();
}

LocalizationService::~LocalizationService() { release(); }

namespace {
int matched_writers(dds::DataReader* reader) {
  dds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}
}  // namespace

int LocalizationService::matched_beacon_writers() const { return matched_writers(beacon_reader_); }
int LocalizationService::matched_photodiode_writers() const { return matched_writers(sample_reader_); }

ServiceStats LocalizationService::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ServiceStats s = counters_;
  s.input = matcher_.stats();
  s.estimator = estimator_->stats();
  if (lights_) s.fixed_lights = lights_->stats();
  s.misbehaviour = misbehaviour_.stats();
  return s;
}

void LocalizationService::handle_beacon(const BeaconData& beacon) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The detector judges what the matcher accepted, before the samples this beacon completes
  // (interpolated on it) go on: a beacon that flags its station withholds them.
  const std::uint64_t accepted = matcher_.stats().beacons_accepted;
  auto matched = matcher_.add_beacon(beacon);
  if (matcher_.stats().beacons_accepted > accepted) misbehaviour_.add_beacon(beacon);
  // Streams that ended with this beacon end before the samples it completes go on (those are of
  // stations still held, or of the restarted clock's new time base).
  end_streams();
  publish(matched);
}

void LocalizationService::handle_beacon_end(const eprosima::fastrtps::rtps::InstanceHandle_t& instance) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Fast DDS 2.9 fills in neither the key of a not-alive sample nor get_key_value (unsupported):
  // the station is the neighbour held whose key hashes to the instance. The ego's own beacons
  // ending ends no neighbour's stream: its poses stop as its samples stop matching.
  msg::BeaconPubSubType type;
  for (const std::uint32_t id : matcher_.neighbours()) {
    msg::Beacon key;
    key.station_id(id);
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    if (!type.getKey(&key, &handle) || !(handle == instance)) continue;
    matcher_.forget(id);
    ++counters_.neighbours_left;
    estimator_->forget(id);
    dispose_pose(id);
    return;
  }
}

void LocalizationService::end_streams() {
  // Called with mutex_ held.
  for (const auto& e : matcher_.take_ended()) {
    if (e.station_id != station_id_) {
      estimator_->forget(e.station_id);
      dispose_pose(e.station_id);
      continue;
    }
    // The ego's clock restarted: every pose so far is of the old time base.
    estimator_->reset();
    misbehaviour_.restart_clock();
    const std::set<std::uint32_t> alive = pose_instances_;
    for (const auto id : alive) dispose_pose(id);
  }
}

void LocalizationService::dispose_pose(std::uint32_t neighbour) {
  if (pose_instances_.erase(neighbour) == 0) return;  // none published since it began
  msg::RelativePose key;
  key.ego_station_id(station_id_);
  key.neighbour_station_id(neighbour);
  if (pose_writer_->writer().dispose(&key, eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
      ReturnCode_t::RETCODE_OK)
    ++counters_.pose_instances_disposed;
  else
    ++counters_.publish_failures;
}

void LocalizationService::handle_sample(const PhotodiodeData& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A neighbour in sight: its beacons pass from now on (its first samples wait for them).
  if (beacon_filter_ && sample.rx_station_id == station_id_) beacon_filter_->saw(sample.tx_station_id, sample.time_s);
  // Another vehicle's samples (an unfiltered reader) go on to the matcher, which counts them.
  if (lights_ && sample.rx_station_id == station_id_ && lights_->knows(sample.tx_station_id)) {
    if (auto fix = lights_->add(sample)) publish(*fix);
    return;
  }
  publish(matcher_.add_sample(sample));
}

void LocalizationService::publish(const AbsolutePoseEstimate& fix) {
  msg::AbsolutePose out = to_msg(fix);
  if (absolute_writer_->writer().write(&out))
    ++counters_.absolute_poses_published;
  else
    ++counters_.publish_failures;
}

void LocalizationService::publish(const std::vector<MatchedSample>& matched) {
  // Called with mutex_ held; writing to another topic does not call back into this service.
  for (const auto& m : matched) {
    if (!misbehaviour_.admit(m)) continue;  // an excluded neighbour's
    for (const auto& pose : misbehaviour_.filter(estimator_->add(m))) {
      msg::RelativePose out = to_msg(pose);
      if (pose_writer_->writer().write(&out)) {
        ++counters_.poses_published;
        pose_instances_.insert(pose.neighbour_station_id);
      } else {
        ++counters_.publish_failures;
      }
    }
  }
}

}  // namespace v2vlp::participants
