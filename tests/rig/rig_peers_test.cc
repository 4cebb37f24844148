// DiscoverPeers (`clearance self-check --peers`, issue 25): the rig nodes of a local rig are
// listed with their role, host, process and endpoints, all matching the profile; endpoints that
// cannot match are named with the rule they break, and Fast DDS's own matching agrees.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <thread>

#include "rig/dds_peers.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;
namespace fdds = eprosima::fastdds::dds;

namespace {

const rig::PeerParticipant* ByPid(const rig::PeerReport& r, pid_t pid) {
  for (const auto& p : r.participants)
    if (p.pid == std::to_string(pid)) return &p;
  return nullptr;
}
const rig::PeerEndpoint* Endpoint(const rig::PeerParticipant& p, const std::string& topic, bool writer) {
  for (const auto& e : p.endpoints)
    if (e.topic == topic && e.writer == writer) return &e;
  return nullptr;
}
std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "; ";
  return s;
}

TEST(RigPeers, the_nodes_of_a_local_rig_are_listed_with_host_process_and_matching_endpoints) {
  rig::LocalRigOptions o;
  o.plant_exe = CLEARRIG_RIG_PLANT;
  o.scas_exe = CLEARRIG_RIG_SCAS;
  o.dds.domain = test::ExtraTestDomain();
  rig::LocalRig local(o);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the nodes' participants up
  rig::DdsNodeOptions d;
  d.domain = o.dds.domain;
  const rig::PeerReport r = rig::DiscoverPeers(d, std::chrono::milliseconds(2500));
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof(host) - 1), 0);

  const rig::PeerParticipant* plant = ByPid(r, local.plant().pid());
  const rig::PeerParticipant* scas = ByPid(r, local.scas().pid());
  ASSERT_NE(plant, nullptr) << rig::PeerReportJson(r);
  ASSERT_NE(scas, nullptr) << rig::PeerReportJson(r);
  EXPECT_EQ(plant->Role(), "plant");
  EXPECT_EQ(scas->Role(), "scas");
  EXPECT_EQ(plant->name, "rig-plant");
  EXPECT_EQ(plant->host, host);
  EXPECT_EQ(scas->host, host);
  // The ICD's topic table: the plant writes sensors, pilot, trace, status and reads config,
  // control, actuators; the SCAS writes actuators, status and reads config, control, sensors, pilot.
  for (const char* t : {"clearrig/sensors", "clearrig/pilot", "clearrig/trace", "clearrig/status"})
    EXPECT_NE(Endpoint(*plant, t, true), nullptr) << t;
  for (const char* t : {"clearrig/config", "clearrig/control", "clearrig/actuators"})
    EXPECT_NE(Endpoint(*plant, t, false), nullptr) << t;
  EXPECT_EQ(plant->endpoints.size(), 7u);
  for (const char* t : {"clearrig/actuators", "clearrig/status"}) EXPECT_NE(Endpoint(*scas, t, true), nullptr) << t;
  for (const char* t : {"clearrig/config", "clearrig/control", "clearrig/sensors", "clearrig/pilot"})
    EXPECT_NE(Endpoint(*scas, t, false), nullptr) << t;
  EXPECT_EQ(scas->endpoints.size(), 6u);
  EXPECT_EQ(r.Mismatches(), 0) << rig::PeerReportJson(r);
  EXPECT_TRUE(r.Has("plant") && r.Has("scas"));
  EXPECT_FALSE(r.Has("driver"));
  // Every node on the loopback profile: its locators are shared memory or 127.0.0.1.
  for (const auto* p : {plant, scas}) {
    ASSERT_FALSE(p->locators.empty());
    for (const auto& l : p->locators)
      EXPECT_TRUE(l.find("SHM") == 0 || l.find("127.0.0.1") != std::string::npos) << l;
  }
}

TEST(RigPeers, endpoints_that_cannot_match_are_named_with_the_rule_and_fast_dds_agrees) {
  const int domain = test::ExtraTestDomain();
  rig::DdsNodeOptions d;
  d.domain = domain;
  d.name = "rogue";
  rig::DdsNode rogue(d);
  auto* part = rogue.participant();
  // A best-effort, automatic-liveliness actuator writer with the default (infinite) lease (the
  // profile's reader: reliable, manual by topic, 0.5 s), a transient-local trace reader (the profile's writer: volatile), a sensor writer
  // of another type name.
  fdds::TypeSupport act(new idl::ActuatorFramePubSubType());
  act.register_type(part);
  fdds::Topic* act_topic = part->create_topic("clearrig/actuators", act.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  wq.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  fdds::DataWriter* bad_writer = rogue.publisher()->create_datawriter(act_topic, wq);
  ASSERT_NE(bad_writer, nullptr);
  fdds::TypeSupport trace(new idl::TraceBlockPubSubType());
  trace.register_type(part);
  fdds::Topic* trace_topic = part->create_topic("clearrig/trace", trace.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  fdds::DataReader* bad_reader = rogue.subscriber()->create_datareader(trace_topic, rq);
  ASSERT_NE(bad_reader, nullptr);
  fdds::TypeSupport other(new idl::PilotCommandPubSubType());
  other.register_type(part, "vendor::SensorFrame");
  fdds::Topic* sensors_topic = part->create_topic("clearrig/sensors", "vendor::SensorFrame", fdds::TOPIC_QOS_DEFAULT);
  fdds::DataWriter* wrong_type = rogue.publisher()->create_datawriter(sensors_topic, fdds::DATAWRITER_QOS_DEFAULT);
  ASSERT_NE(wrong_type, nullptr);

  // Fast DDS's own verdict on the first: a reader with the profile's actuator QoS (another
  // participant) reports the writer incompatible.
  rig::DdsNodeOptions pd;
  pd.domain = domain;
  pd.name = "profile-reader";
  rig::DdsNode profile_side(pd);
  auto reader = profile_side.MakeReader<idl::ActuatorFrame>();

  const rig::PeerReport r = rig::DiscoverPeers(d, std::chrono::milliseconds(2500));
  const rig::PeerParticipant* p = nullptr;
  for (const auto& x : r.participants)
    if (x.name == "rogue") p = &x;
  ASSERT_NE(p, nullptr) << rig::PeerReportJson(r);
  EXPECT_EQ(p->Role(), "plant");  // it writes clearrig/sensors
  const auto* w = Endpoint(*p, "clearrig/actuators", true);
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(Joined(w->problems),
            "reliability: writer best effort, reader reliable; liveliness: writer automatic, reader manual by topic; "
            "liveliness lease: writer infinite, reader 0.5 s; ");
  const auto* t = Endpoint(*p, "clearrig/trace", false);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(Joined(t->problems), "durability: writer volatile, reader transient local; ");
  const auto* s = Endpoint(*p, "clearrig/sensors", true);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(Joined(s->problems), "type 'vendor::SensorFrame', this profile's is 'clearrig::idl::SensorFrame'; ");
  EXPECT_EQ(r.Mismatches(), 3);
  EXPECT_GT(reader->incompatible_qos(), 0);
  EXPECT_EQ(reader->matched(), 0);
  // The profile's own reader, listed too, matches its profile.
  bool listed = false;
  for (const auto& x : r.participants) {
    if (x.name != "profile-reader") continue;
    listed = true;
    const auto* pr = Endpoint(x, "clearrig/actuators", false);
    ASSERT_NE(pr, nullptr);
    EXPECT_TRUE(pr->problems.empty()) << Joined(pr->problems);
  }
  EXPECT_TRUE(listed);

  reader.reset();
  rogue.publisher()->delete_datawriter(bad_writer);
  rogue.publisher()->delete_datawriter(wrong_type);
  rogue.subscriber()->delete_datareader(bad_reader);
}

}  // namespace
