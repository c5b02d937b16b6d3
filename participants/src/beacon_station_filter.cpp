#include "v2vlp/participants/beacon_station_filter.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "v2vlp/participants/rx_station_filter.hpp"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

void BeaconStationFilterOptions::validate() const {
  if (!(std::isfinite(keep_s) && keep_s > 0.0))
    throw std::invalid_argument("BeaconStationFilterOptions.keep_s must be finite and > 0");
}

struct BeaconStationFilter::State {
  std::uint32_t ego = 0;
  double keep_s = 0.0;
  mutable std::mutex mutex;  // saw() runs on the sample reader's thread, passes() on the beacon reader's
  std::unordered_map<std::uint32_t, double> last_seen;  // station -> latest sample time
  double latest_s = -INFINITY, pruned_s = -INFINITY;
};

namespace {

class Filter final : public dds::IContentFilter {
 public:
  explicit Filter(std::shared_ptr<const BeaconStationFilter::State> state) : state_(std::move(state)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    // station_id leads a Beacon as rx_station_id leads a PhotodiodeSample: the same reader.
    const auto id = serialized_rx_station_id(payload);
    // A payload this filter cannot read passes: the reader and the frame matcher judge it.
    if (!id || *id == state_->ego) return true;
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->last_seen.count(*id) > 0;
  }

 private:
  std::shared_ptr<const BeaconStationFilter::State> state_;
};

std::atomic<unsigned> class_counter{0};

}  // namespace

class BeaconStationFilterFactory final : public dds::IContentFilterFactory {
 public:
  explicit BeaconStationFilterFactory(std::shared_ptr<const BeaconStationFilter::State> state)
      : state_(std::move(state)) {}
  ReturnCode create_content_filter(const char* /*filter_class_name*/, const char* type_name,
                                   const dds::TopicDataType* /*data_type*/, const char* filter_expression,
                                   const ParameterSeq& filter_parameters, dds::IContentFilter*& filter_instance) override {
    if (type_name == nullptr || std::strcmp(type_name, "v2vlp::msg::Beacon") != 0) return ReturnCode::RETCODE_BAD_PARAMETER;
    if (filter_expression != nullptr && std::strcmp(filter_expression, kBeaconStationFilterExpression) != 0)
      return ReturnCode::RETCODE_BAD_PARAMETER;
    if (filter_parameters.length() != 0) return ReturnCode::RETCODE_BAD_PARAMETER;
    if (filter_instance == nullptr) filter_instance = new Filter(state_);
    return ReturnCode::RETCODE_OK;
  }
  ReturnCode delete_content_filter(const char* /*filter_class_name*/, dds::IContentFilter* filter_instance) override {
    delete static_cast<Filter*>(filter_instance);
    return ReturnCode::RETCODE_OK;
  }

 private:
  std::shared_ptr<const BeaconStationFilter::State> state_;
};

BeaconStationFilter::BeaconStationFilter(dds::DomainParticipant& participant, std::uint32_t ego,
                                         BeaconStationFilterOptions options)
    : participant_(participant),
      class_name_("V2VLP_BEACON_STATIONS_" + std::to_string(class_counter.fetch_add(1))),
      state_(std::make_shared<State>()) {
  options.validate();
  state_->ego = ego;
  state_->keep_s = options.keep_s;
  factory_ = std::make_unique<BeaconStationFilterFactory>(state_);
  if (participant_.register_content_filter_factory(class_name_.c_str(), factory_.get()) != ReturnCode::RETCODE_OK)
    throw std::runtime_error("register content filter factory " + class_name_);
}

BeaconStationFilter::~BeaconStationFilter() { participant_.unregister_content_filter_factory(class_name_.c_str()); }

void BeaconStationFilter::saw(std::uint32_t station, double time_s) {
  if (!std::isfinite(time_s)) return;  // the matcher counts it
  std::lock_guard<std::mutex> lock(state_->mutex);
  double& last = state_->last_seen.try_emplace(station, time_s).first->second;
  last = std::max(last, time_s);
  state_->latest_s = std::max(state_->latest_s, time_s);
  // Forget the neighbours out of sight, once per second of sample time.
  if (state_->latest_s - state_->pruned_s < 1.0) return;
  state_->pruned_s = state_->latest_s;
  for (auto it = state_->last_seen.begin(); it != state_->last_seen.end();)
    it = state_->latest_s - it->second > state_->keep_s ? state_->last_seen.erase(it) : std::next(it);
}

bool BeaconStationFilter::passes(std::uint32_t station) const {
  if (station == state_->ego) return true;
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->last_seen.count(station) > 0;
}

}  // namespace v2vlp::participants
