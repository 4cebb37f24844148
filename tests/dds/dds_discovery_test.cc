// Several participants in separate processes on one host discover each other with the
// loopback profile (unicast initial peers on 127.0.0.1, no multicast).
#include <gtest/gtest.h>

#include "rig/child_process.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;
using namespace std::chrono_literals;

TEST(Discovery, four_processes_discover_each_other_on_loopback) {
  const int domain = test::TestDomain();
  constexpr int kPeers = 4;
  std::vector<rig::ChildProcess> peers;
  for (int i = 0; i < kPeers; ++i) {
    peers.push_back(rig::ChildProcess::Spawn({CLEARRIG_DDS_PEER, "discover", std::to_string(domain),
                                              std::to_string(100 + i), std::to_string(kPeers), "30"}));
  }
  for (int i = 0; i < kPeers; ++i) {
    auto rc = peers[static_cast<size_t>(i)].Wait(40s);
    ASSERT_TRUE(rc.has_value()) << "peer " << i << " hung";
    EXPECT_EQ(*rc, 0) << "peer " << i << " did not see all " << kPeers << " nodes";
  }
}
