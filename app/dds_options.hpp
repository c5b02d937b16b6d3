#pragma once
// The options the DDS commands share: --domain, --profiles, --participant-profile, --security,
// --identity. Beside options.hpp rather than in it: the offline commands build without the DDS
// layer. Parse with parse_options() (options.hpp), which also fills these in.

#include <boost/program_options.hpp>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "v2vlp/participants/participant.hpp"
#include "v2vlp/participants/profiles.hpp"
#include "v2vlp/participants/security.hpp"

namespace v2vlp::app {

struct DdsOptions {
  int domain = 0;
  std::optional<std::string> profiles;             // --profiles FILE, when given
  std::optional<std::string> participant_profile;  // --participant-profile NAME, when given
  std::optional<std::string> security_dir;         // --security DIR, when given
  std::optional<std::string> identity;             // --identity NAME, when given

  // Loads the QoS profiles: --profiles, else FASTRTPS_DEFAULT_PROFILES_FILE, else the installed
  // file. Returns the file in effect; throws std::runtime_error naming it when it cannot load.
  std::string load_profiles() const { return participants::load_profiles(profiles); }

  // --participant-profile, else v2vlp_participant_secure with --security, else v2vlp_participant.
  std::string participant_profile_name() const {
    if (participant_profile) return *participant_profile;
    return security_dir ? participants::profile::participant_secure : participants::profile::participant;
  }

  // The files of --security DIR --identity NAME; nullopt without --security. Throws
  // std::invalid_argument when only one of the two is given.
  std::optional<participants::SecurityFiles> security() const {
    if (security_dir.has_value() != identity.has_value())
      throw std::invalid_argument(security_dir ? "--security needs --identity NAME (a participant of " + *security_dir + ")"
                                               : std::string("--identity needs --security DIR"));
    if (!security_dir) return std::nullopt;
    return participants::SecurityFiles::from_directory(*security_dir, *identity);
  }

  // Checks --security and --identity and that the files exist, before a command's real work:
  // throws naming the option or the file.
  void validate() const {
    if (const auto files = security()) files->check();
  }

  // The command's participant (load_profiles() first), secured with --security. Throws naming a
  // missing security file or the profile.
  std::unique_ptr<participants::OwnedParticipant> make_participant() const {
    if (const auto files = security())
      return std::make_unique<participants::OwnedParticipant>(domain, participant_profile_name(), *files);
    return std::make_unique<participants::OwnedParticipant>(domain, participant_profile_name());
  }

  // "domain N", plus ", secured as NAME" with --security: for the commands' start-up line.
  std::string describe() const {
    std::string s = "domain " + std::to_string(domain);
    if (security_dir && identity) s += ", secured as " + *identity + " (" + *security_dir + ")";
    return s;
  }
};

// --profiles FILE alone (`v2vlp demo` picks its own domains and participant profile). `profiles`
// stays empty unless the option is given.
inline void add_profiles_option(boost::program_options::options_description& opts,
                                std::optional<std::string>& profiles) {
  opts.add_options()(
      "profiles",
      boost::program_options::value<std::string>()->notifier([&profiles](const std::string& f) { profiles = f; }),
      "QoS profiles XML (default: FASTRTPS_DEFAULT_PROFILES_FILE, else the installed one)");
}

// --domain N, --profiles FILE, --participant-profile NAME, --security DIR and --identity NAME
// into `dds`; the defaults are the values `dds` holds.
inline void add_dds_options(boost::program_options::options_description& opts, DdsOptions& dds) {
  namespace po = boost::program_options;
  opts.add_options()("domain", po::value(&dds.domain)->default_value(dds.domain), "DDS domain id, 0..232");
  add_profiles_option(opts, dds.profiles);
  auto into = [](std::optional<std::string>& target) {
    return po::value<std::string>()->notifier([&target](const std::string& v) { target = v; });
  };
  opts.add_options()("participant-profile", into(dds.participant_profile),
                     "participant profile name (default v2vlp_participant, with --security "
                     "v2vlp_participant_secure; v2vlp_participant_discovery_client: through a Discovery Server)")
      ("security", into(dds.security_dir),
       "DDS-Security on (authentication, access control, encryption): the directory of "
       "scripts/make_security.sh (ca_cert.pem, governance.smime, NAME/...); needs --identity")
      ("identity", into(dds.identity),
       "with --security: this participant's name there (DIR/NAME/cert.pem, key.pem, permissions.smime)");
}

}  // namespace v2vlp::app
