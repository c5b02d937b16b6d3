#include "v2vlp/participants/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <stdexcept>

#include "v2vlp/participants/topics.hpp"

namespace v2vlp::participants {

namespace dds = eprosima::fastdds::dds;

namespace {

void check_domain(int domain_id) {
  if (domain_id < 0 || domain_id > kMaxDomainId)
    throw std::invalid_argument("domain id " + std::to_string(domain_id) + " outside [0, " +
                                std::to_string(kMaxDomainId) + "]");
}

}  // namespace

OwnedParticipant::OwnedParticipant(int domain_id, const std::string& participant_profile) {
  check_domain(domain_id);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) == ReturnCode_t::RETCODE_OK &&
      security_enabled(qos) && !has_property(qos, security_property::identity_certificate))
    throw std::runtime_error("create participant on domain " + std::to_string(domain_id) + " with profile " +
                             participant_profile +
                             ": the profile switches DDS-Security on but names no identity certificate; give the "
                             "participant's files (--security DIR --identity NAME, or SecurityFiles)");
  register_types();  // before the participant's threads start
  participant_ = factory->create_participant_with_profile(static_cast<dds::DomainId_t>(domain_id), participant_profile);
  if (!participant_)
    throw std::runtime_error("create participant on domain " + std::to_string(domain_id) + " with profile " +
                             participant_profile + " (is the profile loaded? see the Fast DDS error above)");
}

OwnedParticipant::OwnedParticipant(int domain_id, const std::string& participant_profile,
                                   const SecurityFiles& security) {
  check_domain(domain_id);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("create secured participant on domain " + std::to_string(domain_id) + ": no profile " +
                             participant_profile + " (are the profiles loaded?)");
  security.apply(qos);  // throws naming a missing file
  register_types();
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain_id), qos);
  if (!participant_)
    throw std::runtime_error("create secured participant on domain " + std::to_string(domain_id) + " with profile " +
                             participant_profile + ": Fast DDS refused the security files (certificate " +
                             security.identity_certificate + ", key " + security.private_key + ", identity CA " +
                             security.identity_ca + ", governance " + security.governance + ", permissions " +
                             security.permissions + ", permissions CA " + security.permissions_ca +
                             "; see the Fast DDS error above)");
}

OwnedParticipant::~OwnedParticipant() {
  // Whatever the services left (they delete their own entities; this is the safety net).
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace v2vlp::participants
