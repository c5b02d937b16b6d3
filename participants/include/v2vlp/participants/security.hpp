#pragma once
// DDS-Security with Fast DDS's builtin plugins: authentication (PKI-DH), access control
// (Access-Permissions: signed governance and permissions documents) and encryption
// (AES-GCM-GMAC). Fast DDS reads them from the DomainParticipantQos properties; SecurityFiles
// names one participant's six files and writes those properties. scripts/make_security.sh makes
// a test set in the layout of from_directory().

#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace v2vlp::participants {

// The plugins, switched on by these property values (also in qos/v2vlp_profiles.xml's
// v2vlp_participant_secure profile).
namespace security_property {
inline constexpr const char* auth_plugin = "dds.sec.auth.plugin";
inline constexpr const char* auth_plugin_value = "builtin.PKI-DH";
inline constexpr const char* identity_ca = "dds.sec.auth.builtin.PKI-DH.identity_ca";
inline constexpr const char* identity_certificate = "dds.sec.auth.builtin.PKI-DH.identity_certificate";
inline constexpr const char* private_key = "dds.sec.auth.builtin.PKI-DH.private_key";
inline constexpr const char* access_plugin = "dds.sec.access.plugin";
inline constexpr const char* access_plugin_value = "builtin.Access-Permissions";
inline constexpr const char* permissions_ca = "dds.sec.access.builtin.Access-Permissions.permissions_ca";
inline constexpr const char* governance = "dds.sec.access.builtin.Access-Permissions.governance";
inline constexpr const char* permissions = "dds.sec.access.builtin.Access-Permissions.permissions";
inline constexpr const char* crypto_plugin = "dds.sec.crypto.plugin";
inline constexpr const char* crypto_plugin_value = "builtin.AES-GCM-GMAC";
}  // namespace security_property

// One participant's security files (paths; PEM certificates and key, S/MIME-signed XML).
struct SecurityFiles {
  std::string identity_ca;           // the CA that signed every participant's identity certificate
  std::string identity_certificate;  // this participant's certificate (its subject is its permissions' subject)
  std::string private_key;           // its private key (unencrypted PEM)
  std::string permissions_ca;        // the CA that signed the governance and permissions documents
  std::string governance;            // the domain's governance, signed
  std::string permissions;           // this participant's permissions, signed

  // make_security.sh's layout: DIR/ca_cert.pem (identity and permissions CA),
  // DIR/governance.smime, DIR/IDENTITY/{cert.pem,key.pem,permissions.smime}. Paths only: check()
  // or apply() finds out whether they exist.
  static SecurityFiles from_directory(const std::string& dir, const std::string& identity);

  // Throws std::runtime_error naming the first file that is missing or unreadable (and which
  // of the six it is), std::invalid_argument when a path is empty.
  void check() const;

  // check(), then sets the plugins' nine properties on `qos` ("file:" URIs of absolute paths),
  // replacing properties of the same names. Fast DDS checks the contents (signatures, subject
  // names) when the participant is created.
  void apply(eprosima::fastdds::dds::DomainParticipantQos& qos) const;
};

// True when `qos` names any of the security plugins (e.g. a profile like v2vlp_participant_secure).
bool security_enabled(const eprosima::fastdds::dds::DomainParticipantQos& qos);
// True when `qos` has a property of that name (security_property::*).
bool has_property(const eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& name);

}  // namespace v2vlp::participants
