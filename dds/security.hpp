// DDS Security for a participant: the credentials of one role, from a folder that
// scripts/dds-security made (OMG DDS Security 1.1 with Cyclone DDS 0.10's built-in plugins:
// PKI-DH authentication, signed governance and permissions, AES-GCM). docs/dds.md, "Security".
//
//   DIR/identity_ca.pem, permissions_ca.pem, governance.p7s, crl.pem (optional)
//   DIR/roles/ROLE/cert.pem, key.pem, permissions.p7s
//
// Cyclone reports a bad credential as a participant that cannot be created, with the reason only
// in its log. check_security() looks at everything first, the way Cyclone will, and throws one
// line that names the file and what is wrong with it: a missing or unreadable file, a certificate
// not yet valid or expired, not issued by the identity CA or revoked, a key that is not the
// certificate's, a document not signed by the permissions CA or edited after signing, a
// governance or grant that does not cover the domain, a grant for another subject, and a role
// whose permissions do not allow what the program is about to do.
// Everything here runs at set-up: not RT-safe.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace adrc::dds {

class Qos;

// Credentials that do not allow the participant to start: one line, naming the file.
class SecurityError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Security {
  std::string dir;   // --dds-security DIR (as given; made absolute by files())
  std::string role;  // --dds-role ROLE: the folder DIR/roles/ROLE
};

// Absolute paths of the files of one role.
struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance, crl;  // crl: empty if DIR has none
  std::string certificate, private_key, permissions;
};

// What a program is about to do, by topic type name ("Telemetry", "AttitudeReference", ...):
// the role's permissions must allow each of these on "<prefix>/<type>".
struct TopicUse {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

// Throws SecurityError for a bad role name ([A-Za-z0-9_.-], not "." or "..") or a missing DIR.
SecurityFiles security_files(const Security& security);

// Every check of the top of this file, for a participant on `domain_id` that uses `use` on topics
// named "<topic_prefix>/<type>". Throws SecurityError.
void check_security(const Security& security, int domain_id, std::string_view topic_prefix,
                    const TopicUse& use);

// The participant QoS that turns the three plugins on with these files (the dds.sec.* properties
// of the DDS Security specification, and Cyclone's org.eclipse.cyclonedds.sec.auth.crl).
// Throws SecurityError like security_files().
Qos security_qos(const Security& security);

// "role operator from /path/to/DIR": for messages.
std::string describe_security(const Security& security);

// Shell-style pattern match of DDS Security topic expressions (*, ?, [seq], [!seq]). Pure.
bool topic_matches(std::string_view pattern, std::string_view topic) noexcept;

}  // namespace adrc::dds
