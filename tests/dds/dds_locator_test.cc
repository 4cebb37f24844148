// The default profile keeps all traffic on this host: every locator a participant announces,
// listens on or sends from is shared memory or 127.0.0.1, and no multicast is configured.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "rig/dds_locators.h"
#include "rig/dds_node.h"
#include "rig/dds_self_check.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

// Records the locators other participants announce in discovery (their real locators).
class DiscoveryRecorder : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    const auto& p = info.info;
    for (const auto& l : p.metatraffic_locators.unicast) metatraffic_.push_back(l);
    for (const auto& l : p.metatraffic_locators.multicast) multicast_.push_back(l);
    for (const auto& l : p.default_locators.unicast) user_.push_back(l);
    for (const auto& l : p.default_locators.multicast) multicast_.push_back(l);
    ++discovered_;
  }
  std::mutex mutex_;
  std::vector<Locator_t> metatraffic_, user_, multicast_;
  int discovered_ = 0;
};

TEST(LoopbackProfile, participant_qos_has_no_builtin_transports_and_no_multicast) {
  rig::DdsNode node({test::TestDomain(), "", rig::kLoopbackProfile, "qos"});
  const auto qos = node.participant()->get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  for (const auto& l : qos.wire_protocol().builtin.metatrafficUnicastLocatorList) {
    EXPECT_TRUE(rig::IsLocalLocator(l)) << rig::LocatorString(l);
  }
  for (const auto& l : qos.wire_protocol().builtin.initialPeersList) {
    EXPECT_TRUE(rig::IsLocalLocator(l)) << rig::LocatorString(l);
  }
  EXPECT_FALSE(qos.wire_protocol().builtin.initialPeersList.empty());
  // A short lease (seconds), not the 20 s default.
  EXPECT_LE(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 3);
}

TEST(LoopbackProfile, announced_listening_and_sending_locators_are_local) {
  const int domain = test::TestDomain();
  rig::DdsNode a({domain, "", rig::kLoopbackProfile, "locator_a"});
  auto writer = a.MakeWriter<idl::SensorFrame>();
  auto reader = a.MakeReader<idl::ActuatorFrame>();

  DiscoveryRecorder recorder;
  rig::DdsNode b({domain, "", rig::kLoopbackProfile, "locator_b"});
  b.participant()->set_listener(&recorder);
  auto b_reader = b.MakeReader<idl::SensorFrame>();
  ASSERT_TRUE(writer->WaitForMatched(1, 10s));

  // Announced locators may have been recorded before the listener was attached; wait for a
  // re-announcement (lease announcement 0.5 s) to be safe.
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard<std::mutex> lock(recorder.mutex_);
      if (!recorder.metatraffic_.empty()) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  // Fallback: b's participant proxy of a is also visible through a fresh participant.
  DiscoveryRecorder recorder2;
  rig::DdsNode c({domain, "", rig::kLoopbackProfile, "locator_c"});
  c.participant()->set_listener(&recorder2);
  auto c_reader = c.MakeReader<idl::SensorFrame>();
  ASSERT_TRUE(writer->WaitForMatched(2, 10s));
  std::this_thread::sleep_for(1200ms);
  c.participant()->set_listener(nullptr);
  b.participant()->set_listener(nullptr);

  std::vector<Locator_t> meta, user, mc;
  for (auto* r : {&recorder, &recorder2}) {
    std::lock_guard<std::mutex> lock(r->mutex_);
    meta.insert(meta.end(), r->metatraffic_.begin(), r->metatraffic_.end());
    user.insert(user.end(), r->user_.begin(), r->user_.end());
    mc.insert(mc.end(), r->multicast_.begin(), r->multicast_.end());
  }
  ASSERT_FALSE(meta.empty()) << "no participant discovered";
  ASSERT_FALSE(user.empty());
  for (const auto& l : meta) EXPECT_TRUE(rig::IsLocalLocator(l)) << "metatraffic " << rig::LocatorString(l);
  bool has_shm = false, has_udp_lo = false;
  for (const auto& l : user) {
    EXPECT_TRUE(rig::IsLocalLocator(l)) << "user " << rig::LocatorString(l);
    has_shm = has_shm || l.kind == LOCATOR_KIND_SHM;
    has_udp_lo = has_udp_lo || l.kind == LOCATOR_KIND_UDPv4;
  }
  // Fast DDS 2.9 announces only the shared-memory user locator when SHM is available; UDP
  // (127.0.0.1) carries discovery. Either way every locator must be local.
  EXPECT_TRUE(has_shm) << "no shared-memory user locator announced";
  for (const auto& l : meta) std::printf("metatraffic locator %s\n", rig::LocatorString(l).c_str());
  for (const auto& l : user) std::printf("user locator %s%s\n", rig::LocatorString(l).c_str(), has_udp_lo ? "" : "");
  for (const auto& l : mc) ADD_FAILURE() << "multicast locator announced: " << rig::LocatorString(l);

  eprosima::fastdds::rtps::LocatorList list;
  ASSERT_EQ(writer->raw()->get_sending_locators(list), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  for (const auto& l : list) EXPECT_TRUE(rig::IsLocalLocator(l)) << "sending " << rig::LocatorString(l);
  list.clear();
  ASSERT_EQ(reader->raw()->get_listening_locators(list), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(list.empty());
  for (const auto& l : list) EXPECT_TRUE(rig::IsLocalLocator(l)) << "listening " << rig::LocatorString(l);
}

TEST(LoopbackProfile, self_check_passes_and_prints_locators) {
  std::ostringstream log;
  rig::DdsNodeOptions opt;
  opt.domain = test::TestDomain();
  EXPECT_TRUE(rig::DdsSelfCheck(log, opt)) << log.str();
  EXPECT_NE(log.str().find("127.0.0.1"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("self-check ok"), std::string::npos) << log.str();
}

TEST(LoopbackProfile, locator_classification) {
  Locator_t udp(LOCATOR_KIND_UDPv4, 7411);
  eprosima::fastrtps::rtps::IPLocator::setIPv4(udp, 127, 0, 0, 1);
  EXPECT_TRUE(rig::IsLocalLocator(udp));
  eprosima::fastrtps::rtps::IPLocator::setIPv4(udp, 192, 168, 1, 5);
  EXPECT_FALSE(rig::IsLocalLocator(udp));
  eprosima::fastrtps::rtps::IPLocator::setIPv4(udp, 239, 255, 0, 1);
  EXPECT_FALSE(rig::IsLocalLocator(udp));
  Locator_t shm(LOCATOR_KIND_SHM, 7413);
  EXPECT_TRUE(rig::IsLocalLocator(shm));
}

}  // namespace
