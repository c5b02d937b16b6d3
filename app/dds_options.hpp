#pragma once
// The options the DDS commands share: --domain, --profiles, --participant-profile. Beside
// options.hpp rather than in it: the offline commands build without the DDS layer. Parse with
// parse_options() (options.hpp), which also fills these in.

#include <boost/program_options.hpp>
#include <optional>
#include <string>

#include "v2vlp/participants/profiles.hpp"

namespace v2vlp::app {

struct DdsOptions {
  int domain = 0;
  std::optional<std::string> profiles;  // --profiles FILE, when given
  std::string participant_profile = participants::profile::participant;

  // Loads the QoS profiles: --profiles, else FASTRTPS_DEFAULT_PROFILES_FILE, else the installed
  // file. Returns the file in effect; throws std::runtime_error naming it when it cannot load.
  std::string load_profiles() const { return participants::load_profiles(profiles); }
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

// --domain N, --profiles FILE and --participant-profile NAME into `dds`; the defaults are the
// values `dds` holds.
inline void add_dds_options(boost::program_options::options_description& opts, DdsOptions& dds) {
  namespace po = boost::program_options;
  opts.add_options()("domain", po::value(&dds.domain)->default_value(dds.domain), "DDS domain id, 0..232");
  add_profiles_option(opts, dds.profiles);
  opts.add_options()("participant-profile",
                     po::value(&dds.participant_profile)->default_value(dds.participant_profile),
                     "participant profile name (v2vlp_participant_discovery_client: through a Discovery Server)");
}

}  // namespace v2vlp::app
