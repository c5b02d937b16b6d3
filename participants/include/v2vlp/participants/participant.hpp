#pragma once
// A DomainParticipant for the v2vlp commands and tests, created from a participant profile
// (load_profiles() first) and deleted on destruction. An in-vehicle application does not need
// this: it attaches the services to the participant it already owns.

#include <string>

#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/security.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace v2vlp::participants {

// The largest DDS domain id whose RTPS UDP ports (7400 + 250 * id + ...) still fit in 16 bits.
inline constexpr int kMaxDomainId = 232;

class OwnedParticipant {
 public:
  // Throws std::invalid_argument unless 0 <= domain_id <= kMaxDomainId, std::runtime_error
  // naming the profile when Fast DDS cannot create the participant.
  // A profile that switches DDS-Security on (e.g. v2vlp_participant_secure) but names none of
  // the participant's files throws std::runtime_error saying so: give them with the overload below.
  explicit OwnedParticipant(int domain_id, const std::string& participant_profile = profile::participant);
  // DDS-Security on: the profile's QoS plus the security plugins and this participant's files
  // (SecurityFiles::apply). Throws std::runtime_error naming a missing or unreadable file before
  // anything is created, and naming the files when Fast DDS refuses them (a bad signature, a
  // certificate the CA did not sign, permissions for another subject, ...).
  OwnedParticipant(int domain_id, const std::string& participant_profile, const SecurityFiles& security);
  ~OwnedParticipant();
  OwnedParticipant(const OwnedParticipant&) = delete;
  OwnedParticipant& operator=(const OwnedParticipant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& get() const { return *participant_; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace v2vlp::participants
