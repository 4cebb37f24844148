#pragma once
// A DDS domain id for one test process, so concurrent test runs do not see each other.
#include <unistd.h>

namespace clearrig::test {
/// Domain id in [20, 219] derived from the process id (valid Fast DDS domains are 0..232).
inline int TestDomain() { return 20 + static_cast<int>(::getpid() % 200); }
}  // namespace clearrig::test
