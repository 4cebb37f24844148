// A hostile or broken writer on a rig topic (issue 26): samples whose bytes are not CDR (the
// encapsulation kind, payload byte 1, is neither CDR_BE nor CDR_LE) on clearrig/config, the
// topic every plant reads. fastddsgen's deserialize catches only NotEnoughMemoryException, so
// without the project's guard (rig/topics.h, GuardedPubSubType) such a sample throws out of
// DataReader::take_next_sample into the node. With it the sample is refused and the reader
// takes the next valid one.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "rig/dds_node.h"
#include "tests/dds/idl_samples.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

namespace {

// The generated type support, but every sample it writes says it is not CDR.
class NotCdrPlantConfig final : public idl::PlantConfigPubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!idl::PlantConfigPubSubType::serialize(data, payload)) return false;
    payload->data[1] = 0x7f;  // encapsulation kind: not CDR
    return true;
  }
};

TEST(HostileSamples, samples_that_are_not_cdr_are_refused_and_the_reader_takes_the_next_valid_one) {
  const int domain = test::TestDomain();
  rig::DdsNode victim(rig::DdsNodeOptions{domain, "", rig::kLoopbackProfile, "victim"});
  rig::DdsNode good(rig::DdsNodeOptions{domain, "", rig::kLoopbackProfile, "good"});
  rig::DdsNode rogue(rig::DdsNodeOptions{domain, "", rig::kLoopbackProfile, "rogue"});
  auto reader = victim.MakeReader<idl::PlantConfig>();
  // GIVEN a rogue writer on the plant's config topic, same type name, same QoS, bytes not CDR
  fdds::TypeSupport ts(new NotCdrPlantConfig());
  ASSERT_EQ(ts.register_type(rogue.participant()), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = rogue.participant()->create_topic(rig::kTopicConfig, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  ASSERT_EQ(rogue.publisher()->get_datawriter_qos_from_profile(rig::kTopicConfig, q),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DataWriter* w = rogue.publisher()->create_datawriter(topic, q);
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(reader->WaitForMatched(1, 10s));
  fdds::PublicationMatchedStatus pm;
  for (int i = 0; i < 500 && (w->get_publication_matched_status(pm), pm.current_count) < 1; ++i)
    std::this_thread::sleep_for(10ms);
  ASSERT_GE(pm.current_count, 1) << "the rogue writer never matched the victim's reader";
  // WHEN it writes three samples and the victim's reader has acknowledged them (they are in
  // its history, reliable)
  idl::PlantConfig bad = test::SamplePlantConfig(7);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(w->write(&bad));
  ASSERT_EQ(w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  // THEN taking them throws nothing and yields no sample
  idl::PlantConfig got;
  bool taken = true;
  EXPECT_NO_THROW(taken = reader->Take(got));
  EXPECT_FALSE(taken) << "a sample that is not CDR was taken as a PlantConfig";
  // AND a valid sample written after them is taken
  auto gw = good.MakeWriter<idl::PlantConfig>();
  ASSERT_TRUE(gw->WaitForMatched(1, 10s));
  const idl::PlantConfig sent = test::SamplePlantConfig(9);
  ASSERT_TRUE(gw->Write(sent));
  bool ok = false;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (!ok && std::chrono::steady_clock::now() < end) {
    EXPECT_NO_THROW(ok = reader->Wait(200ms) && reader->Take(got));
  }
  ASSERT_TRUE(ok) << "the valid sample after the hostile ones never arrived";
  EXPECT_TRUE(got == sent);
  rogue.publisher()->delete_datawriter(w);
  rogue.participant()->delete_topic(topic);
}

}  // namespace
