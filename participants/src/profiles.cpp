#include "v2vlp/participants/profiles.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace v2vlp::participants {

namespace fs = std::filesystem;
namespace dds = eprosima::fastdds::dds;

std::optional<std::string> find_installed_profiles_file() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path dir = exe.parent_path();
  for (const fs::path& candidate : {dir.parent_path() / "qos" / kProfilesFileName,
                                    dir.parent_path() / "share" / "v2vlp" / "qos" / kProfilesFileName}) {
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  return std::nullopt;
}

std::string load_profiles(const std::optional<std::string>& explicit_file) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  std::string file;
  if (explicit_file) {
    // Replaces the environment's file: Fast DDS would otherwise load it too, on first use of the
    // factory, and the first definition of a profile name wins.
    ::unsetenv(kProfilesEnvironmentVariable);
    file = *explicit_file;
  } else if (const char* env = std::getenv(kProfilesEnvironmentVariable); env && *env) {
    file = env;
    if (!fs::is_regular_file(file))
      throw std::runtime_error(std::string("load QoS profiles: ") + kProfilesEnvironmentVariable + "=" + file +
                               " is not a readable file");
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("load QoS profiles from " + file + " (" + kProfilesEnvironmentVariable + ")");
    return file;
  } else if (auto installed = find_installed_profiles_file()) {
    file = *installed;
  } else {
    throw std::runtime_error(std::string("load QoS profiles: no ") + kProfilesFileName +
                             " next to the executable (../qos/ or ../share/v2vlp/qos/); give one with " +
                             kProfilesEnvironmentVariable + " or --profiles");
  }
  if (!fs::is_regular_file(file)) throw std::runtime_error("load QoS profiles: " + file + " is not a readable file");
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("load QoS profiles from " + file + " (see the Fast DDS error above)");
  return file;
}

}  // namespace v2vlp::participants
