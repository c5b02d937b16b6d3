#include "v2vlp/participants/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <stdexcept>

#include "v2vlp/participants/topics.hpp"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

OwnedParticipant::OwnedParticipant(int domain_id, const std::string& participant_profile) {
  if (domain_id < 0 || domain_id > kMaxDomainId)
    throw std::invalid_argument("domain id " + std::to_string(domain_id) + " outside [0, " +
                                std::to_string(kMaxDomainId) + "]");
  register_types();  // before the participant's threads start
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant_with_profile(
      static_cast<dds::DomainId_t>(domain_id), participant_profile);
  if (!participant_)
    throw std::runtime_error("create participant on domain " + std::to_string(domain_id) + " with profile " +
                             participant_profile + " (is the profile loaded? see the Fast DDS error above)");
}

OwnedParticipant::~OwnedParticipant() {
  // Whatever the services left (they delete their own entities; this is the safety net).
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace v2vlp::participants
