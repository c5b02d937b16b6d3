#pragma once
// A DomainParticipant for the v2vlp commands and tests, created from a participant profile
// (load_profiles() first) and deleted on destruction. An in-vehicle application does not need
// this: it attaches the services to the participant it already owns.

#include <string>

#include "v2vlp/participants/profiles.hpp"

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
  explicit OwnedParticipant(int domain_id, const std::string& participant_profile = profile::participant);
  ~OwnedParticipant();
  OwnedParticipant(const OwnedParticipant&) = delete;
  OwnedParticipant& operator=(const OwnedParticipant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& get() const { return *participant_; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
};

}  // namespace v2vlp::participants
