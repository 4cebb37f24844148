#pragma once
// DDS domain ids for rigs on one host: concurrent local rigs (campaigns, test processes) must not
// share a domain, or their nodes would answer each other's configurations.

#include <string>

namespace clearrig::rig {

/// An exclusive claim on a DDS domain id among ClearRig processes on this host: an flock()ed
/// file /tmp/clearrig-dds-domain-<id>.lock held for the lease's lifetime (released by the kernel
/// when the process dies, so a crash never leaks a domain), taken only when no participant
/// already listens on the domain's first metatraffic port (7410 + 250 id, RTPS port mapping).
/// Movable, not copyable.
class DomainLease {
 public:
  /// Claims the first free id of [first, last], starting at a pid-dependent offset. Throws
  /// std::runtime_error when every id is taken.
  static DomainLease Acquire(int first = 20, int last = 219);
  DomainLease() = default;
  ~DomainLease();
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  int domain() const { return domain_; }  ///< the claimed id (-1 when empty)

 private:
  int domain_ = -1;
  int fd_ = -1;
};

}  // namespace clearrig::rig
