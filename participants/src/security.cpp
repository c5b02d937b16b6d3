#include "v2vlp/participants/security.hpp"

#include <algorithm>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

namespace v2vlp::participants {

namespace fs = std::filesystem;
namespace dds = eprosima::fastdds::dds;

namespace {

std::vector<std::pair<const char*, const std::string*>> named_files(const SecurityFiles& f) {
  return {{"identity CA", &f.identity_ca},     {"identity certificate", &f.identity_certificate},
          {"private key", &f.private_key},     {"permissions CA", &f.permissions_ca},
          {"governance", &f.governance},       {"permissions", &f.permissions}};
}

// Fast DDS takes "file://" followed by a path; an absolute one keeps the participant independent
// of the working directory.
std::string file_uri(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return "file://" + (ec ? path : absolute.lexically_normal().string());
}

void set_property(dds::DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  auto& props = qos.properties().properties();
  for (auto& p : props) {
    if (p.name() == name) {
      p.value(value);
      return;
    }
  }
  props.emplace_back(name, value);
}

}  // namespace

SecurityFiles SecurityFiles::from_directory(const std::string& dir, const std::string& identity) {
  if (dir.empty()) throw std::invalid_argument("security files: empty directory");
  if (identity.empty()) throw std::invalid_argument("security files in " + dir + ": empty identity name");
  const fs::path d(dir), me = d / identity;
  SecurityFiles f;
  f.identity_ca = (d / "ca_cert.pem").string();
  f.permissions_ca = f.identity_ca;
  f.governance = (d / "governance.smime").string();
  f.identity_certificate = (me / "cert.pem").string();
  f.private_key = (me / "key.pem").string();
  f.permissions = (me / "permissions.smime").string();
  return f;
}

void SecurityFiles::check() const {
  for (const auto& [what, path] : named_files(*this)) {
    if (path->empty()) throw std::invalid_argument(std::string("security files: no ") + what + " file given");
    std::error_code ec;
    if (!fs::is_regular_file(*path, ec))
      throw std::runtime_error(std::string("security files: ") + what + " " + *path + " does not exist or is not a file");
    if (!std::ifstream(*path)) throw std::runtime_error(std::string("security files: ") + what + " " + *path + " is not readable");
  }
}

void SecurityFiles::apply(dds::DomainParticipantQos& qos) const {
  check();
  namespace sp = security_property;
  set_property(qos, sp::auth_plugin, sp::auth_plugin_value);
  set_property(qos, sp::identity_ca, file_uri(identity_ca));
  set_property(qos, sp::identity_certificate, file_uri(identity_certificate));
  set_property(qos, sp::private_key, file_uri(private_key));
  set_property(qos, sp::access_plugin, sp::access_plugin_value);
  set_property(qos, sp::permissions_ca, file_uri(permissions_ca));
  set_property(qos, sp::governance, file_uri(governance));
  set_property(qos, sp::permissions, file_uri(permissions));
  set_property(qos, sp::crypto_plugin, sp::crypto_plugin_value);
}

bool has_property(const dds::DomainParticipantQos& qos, const std::string& name) {
  const auto& props = qos.properties().properties();
  return std::any_of(props.begin(), props.end(), [&](const auto& p) { return p.name() == name; });
}

bool security_enabled(const dds::DomainParticipantQos& qos) {
  return has_property(qos, security_property::auth_plugin) || has_property(qos, security_property::access_plugin) ||
         has_property(qos, security_property::crypto_plugin);
}

}  // namespace v2vlp::participants
