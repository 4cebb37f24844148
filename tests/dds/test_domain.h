#pragma once
// A DDS domain id for one test process, so concurrent test runs (and the local rigs of CLI
// campaigns they start) do not see each other: an exclusive rig::DomainLease held until exit.
#include <vector>

#include "rig/domain_lease.h"

namespace clearrig::test {
/// This process's domain id in [20, 219] (the same one on every call).
inline int TestDomain() {
  static const rig::DomainLease lease = rig::DomainLease::Acquire();
  return lease.domain();
}
/// A further domain id for a second rig in the same process (leased until exit).
inline int ExtraTestDomain() {
  static std::vector<rig::DomainLease> leases;
  leases.push_back(rig::DomainLease::Acquire());
  return leases.back().domain();
}
}  // namespace clearrig::test
