// Two participants in separate processes exchange one sample of every IDL type over the
// loopback profile; every field must come back unchanged.
#include <gtest/gtest.h>

#include <chrono>

#include "rig/child_process.h"
#include "rig/dds_node.h"
#include "tests/dds/idl_samples.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;
using namespace std::chrono_literals;

namespace {

class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = test::TestDomain();
    peer_ = rig::ChildProcess::Spawn({CLEARRIG_DDS_PEER, "echo", std::to_string(domain_), "40"});
    node_ = std::make_unique<rig::DdsNode>(rig::DdsNodeOptions{domain_, "", rig::kLoopbackProfile, "roundtrip"});
  }
  void TearDown() override {
    node_.reset();
    peer_.Stop();
  }

  // GIVEN the echo peer WHEN `sent` is written on T's topic THEN it comes back on clearrig/echo/T.
  template <class T>
  void Check(const T& sent) {
    auto w = node_->MakeWriter<T>();
    auto r = node_->MakeReader<T>(std::string("clearrig/echo/") + rig::TopicTraits<T>::kTypeName);
    ASSERT_TRUE(w->WaitForMatched(1, 10s)) << "peer reader not matched for " << rig::TopicTraits<T>::kTypeName;
    ASSERT_TRUE(r->WaitForMatched(1, 10s)) << "peer writer not matched for " << rig::TopicTraits<T>::kTypeName;
    // Matching is not symmetric in time: the peer's echo writer may match our reader a little
    // after our reader matched it (volatile: an echo written before is lost), so re-send.
    T got;
    bool ok = false;
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (!ok && std::chrono::steady_clock::now() < end) {
      ASSERT_TRUE(w->Write(sent));
      ok = r->Wait(300ms) && r->Take(got);
    }
    ASSERT_TRUE(ok) << "no echo for " << rig::TopicTraits<T>::kTypeName;
    EXPECT_TRUE(got == sent) << "a field of " << rig::TopicTraits<T>::kTypeName << " changed in transit";
    EXPECT_FALSE(got == T()) << "echo is a default sample";
  }

  int domain_ = 0;
  rig::ChildProcess peer_;
  std::unique_ptr<rig::DdsNode> node_;
};

TEST_F(RoundTrip, every_idl_type_round_trips_between_processes) {
  Check(test::SamplePlantConfig(1));
  Check(test::SampleRunControl(2));
  Check(test::SampleSensorFrame(3));
  Check(test::SampleActuatorFrame(4));
  Check(test::SamplePilotCommand(5));
  Check(test::SampleNodeStatus(6));
  Check(test::SampleCampaignProgress(7));
  EXPECT_TRUE(peer_.running()) << "echo peer died";
}

}  // namespace
