#include "rig/dds_security.h"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

namespace clearrig::rig {

std::string SecurityDirFromEnvironment() {
  const char* v = std::getenv("CLEARRIG_SECURITY_DIR");
  return v == nullptr ? "" : v;
}

void ExportSecurityDir(const std::string& dir, const std::string& what) {
  if (dir.empty()) return;
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::invalid_argument(what + ": '" + dir + "' is not a directory (make one with deploy/security/make-pki.sh)");
  char abs[PATH_MAX];
  ::setenv("CLEARRIG_SECURITY_DIR", ::realpath(dir.c_str(), abs) != nullptr ? abs : dir.c_str(), 1);
}

std::vector<std::string> SecurityFiles(const std::string& dir, const std::string& role) {
  return {dir + "/ca.pem", dir + "/" + role + ".pem", dir + "/" + role + ".key", dir + "/governance.smime",
          dir + "/permissions-" + role + ".smime"};
}

namespace {
// Fast DDS 2.9 refuses an expired identity with an empty log line; say which and since when.
void CheckValidity(const std::string& pem) {
  BIO* bio = BIO_new_file(pem.c_str(), "r");
  X509* cert = bio != nullptr ? PEM_read_bio_X509(bio, nullptr, nullptr, nullptr) : nullptr;
  if (bio != nullptr) BIO_free(bio);
  if (cert == nullptr) throw std::runtime_error("DDS security: " + pem + " is not a PEM certificate");
  const auto text = [](const ASN1_TIME* t) {
    BIO* b = BIO_new(BIO_s_mem());
    ASN1_TIME_print(b, t);
    char* data = nullptr;
    const long n = BIO_get_mem_data(b, &data);
    std::string s(data, static_cast<std::size_t>(n));
    BIO_free(b);
    return s;
  };
  const bool early = X509_cmp_current_time(X509_get0_notBefore(cert)) > 0;
  const bool late = X509_cmp_current_time(X509_get0_notAfter(cert)) < 0;
  const std::string why = early ? "is not valid before " + text(X509_get0_notBefore(cert))
                          : late ? "expired on " + text(X509_get0_notAfter(cert)) : "";
  X509_free(cert);
  if (!why.empty()) throw std::runtime_error("DDS security: certificate " + pem + " " + why);
}
}  // namespace

void ApplySecurity(const std::string& dir, const std::string& role, const std::string& participant,
                   eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (role.empty())
    throw std::runtime_error("DDS security (" + dir + "): participant '" + participant + "' has no security role");
  const auto files = SecurityFiles(dir, role);
  for (const auto& f : files) {
    if (::access(f.c_str(), R_OK) != 0)
      throw std::runtime_error("DDS security: missing or unreadable " + f + " (role " + role + " of participant '" +
                               participant + "'; deploy/security/make-pki.sh makes them)");
  }
  CheckValidity(files[1]);
  auto& p = qos.properties().properties();
  const auto set = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + files[0]);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + files[1]);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + files[2]);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + files[0]);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + files[3]);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + files[4]);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace clearrig::rig
