#pragma once
// DDS-Security for the rig (docs/lab.md "Secure lab"): the files a participant of a role needs
// (deploy/security/make-pki.sh lays them out) and the Fast DDS 2.9 properties that switch on
// authentication (PKI-DH), access control (Access-Permissions) and encryption (AES-GCM-GMAC).
// One switch for every binary: --security DIR or CLEARRIG_SECURITY_DIR.

#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace clearrig::rig {

/// The security directory from CLEARRIG_SECURITY_DIR ("" when unset: plain DDS).
std::string SecurityDirFromEnvironment();
/// Sets CLEARRIG_SECURITY_DIR (made absolute) from a command-line value so that child
/// processes inherit it ("" keeps the environment). Throws std::invalid_argument naming
/// `what` when DIR is not a directory.
void ExportSecurityDir(const std::string& dir, const std::string& what = "--security");

/// The files of `role` in `dir`, in the order the properties name them: ca.pem, ROLE.pem,
/// ROLE.key, governance.smime, permissions-ROLE.smime.
std::vector<std::string> SecurityFiles(const std::string& dir, const std::string& role);

/// Adds the DDS-Security properties of `role` from `dir` to `qos`. Throws std::runtime_error
/// naming the first missing or unreadable file (a secure node never starts without its files,
/// and never falls back to plain DDS), or naming the participant when `role` is empty.
void ApplySecurity(const std::string& dir, const std::string& role, const std::string& participant,
                   eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace clearrig::rig
