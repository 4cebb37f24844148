// DDS-Security on the rig (issue 17): participants of deploy/security/make-pki.sh's roles talk
// to each other; a participant without a certificate never matches them; a role's permissions
// refuse the topics the ICD does not give it; an expired identity and a missing file are
// refused at start; the wire (here: the shared-memory segments) carries no plaintext.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "rig/dds_node.h"
#include "rig/dds_security.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;

namespace {

std::string MakePki(const std::string& name, const std::string& extra = "") {
  const std::string dir = "/tmp/clearrig-pki-" + std::to_string(::getpid()) + "-" + name;
  const std::string cmd = "bash " + std::string(std::getenv("CLEARRIG_SOURCE_DIR")) + "/deploy/security/make-pki.sh " + dir +
                          " " + extra + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return dir;
}
const std::string& Pki() {
  static const std::string dir = MakePki("ok");
  return dir;
}

rig::DdsNodeOptions Opt(int domain, const std::string& name, const std::string& role, bool secure = true) {
  rig::DdsNodeOptions o;
  o.domain = domain;
  o.name = name;
  o.security_role = role;
  o.security_dir = secure ? Pki() : std::string();
  return o;
}

template <class W, class R>
bool Matched(W& w, R& r, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (w.matched() > 0 && r.matched() > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Every file of the shared-memory transport of this machine: does any hold `marker`?
bool SharedMemoryHolds(const std::string& marker) {
  DIR* d = ::opendir("/dev/shm");
  if (d == nullptr) return false;
  bool found = false;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.rfind("fast", 0) != 0) continue;  // fastrtps_* (transport ports), fast_datasharing_* (data-sharing)
    std::ifstream in("/dev/shm/" + n, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find(marker) != std::string::npos) found = true;
  }
  ::closedir(d);
  return found;
}

TEST(RigSecurity, a_driver_and_a_plant_with_their_identities_exchange_a_config_and_the_wire_holds_no_plaintext) {
  for (const bool secure : {false, true}) {
    const int domain = test::ExtraTestDomain();
    rig::DdsNode driver(Opt(domain, "driver", "driver", secure));
    rig::DdsNode plant(Opt(domain, "plant", "plant", secure));
    EXPECT_EQ(driver.secure(), secure);
    auto w = driver.MakeWriter<idl::PlantConfig>();
    auto r = plant.MakeReader<idl::PlantConfig>();
    ASSERT_TRUE(Matched(*w, *r, std::chrono::seconds(10))) << (secure ? "secure" : "plain");
    const std::string marker = std::string("MK") + (secure ? "s" : "p") + std::to_string(::getpid()) + "xyzzy";  // < 32 chars
    idl::PlantConfig c;
    c.run_id(42);
    std::copy(marker.begin(), marker.end(), c.point_name().begin());
    ASSERT_TRUE(w->Write(c));
    idl::PlantConfig got;
    bool received = false;
    for (int i = 0; i < 200 && !received; ++i) {
      received = r->Take(got);
      if (!received) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_TRUE(received);
    EXPECT_EQ(std::string(got.point_name().data()), marker);
    // The plain run is the control: the marker is in the shared-memory segments in clear.
    EXPECT_EQ(SharedMemoryHolds(marker), !secure) << (secure ? "plaintext marker in a secure rig's segments" : "control: marker not found in plain segments");
  }
}

TEST(RigSecurity, a_participant_without_a_certificate_never_matches_the_rig_either_way) {
  const int domain = test::ExtraTestDomain();
  rig::DdsNode plant(Opt(domain, "plant", "plant"));
  rig::DdsNode rogue(Opt(domain, "rogue", "", false));
  auto sensors = plant.MakeWriter<idl::SensorFrame>();
  auto stolen = rogue.MakeReader<idl::SensorFrame>();
  auto injector = rogue.MakeWriter<idl::ActuatorFrame>();
  auto actuators = plant.MakeReader<idl::ActuatorFrame>();
  std::this_thread::sleep_for(std::chrono::seconds(3));  // far beyond a secure match on loopback (below)
  EXPECT_EQ(sensors->matched(), 0);
  EXPECT_EQ(stolen->matched(), 0);
  EXPECT_EQ(injector->matched(), 0);
  EXPECT_EQ(actuators->matched(), 0);
  idl::ActuatorFrame a;
  a.run_id(1);
  for (int i = 0; i < 20; ++i) injector->Write(a);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  idl::ActuatorFrame got;
  EXPECT_FALSE(actuators->Take(got)) << "an unauthenticated actuator frame reached the plant";
  // A SCAS with its identity does match, within the same wait.
  rig::DdsNode scas(Opt(domain, "scas", "scas"));
  auto answers = scas.MakeWriter<idl::ActuatorFrame>();
  EXPECT_TRUE(Matched(*answers, *actuators, std::chrono::seconds(10)));
}

TEST(RigSecurity, a_role_cannot_publish_what_the_icd_does_not_give_it) {
  const int domain = test::ExtraTestDomain();
  rig::DdsNode scas(Opt(domain, "scas", "scas"));
  EXPECT_THROW(scas.MakeWriter<idl::PlantConfig>(), std::runtime_error);    // only the driver configures
  EXPECT_THROW(scas.MakeWriter<idl::SensorFrame>(), std::runtime_error);    // only the plant measures
  EXPECT_THROW(scas.MakeReader<idl::TraceBlock>(), std::runtime_error);     // only the driver records
  EXPECT_NO_THROW(scas.MakeWriter<idl::ActuatorFrame>());
  rig::DdsNode plant(Opt(domain, "plant", "plant"));
  EXPECT_THROW(plant.MakeWriter<idl::ActuatorFrame>(), std::runtime_error);
  rig::DdsNode monitor(Opt(domain, "monitor", "monitor"));
  EXPECT_THROW(monitor.MakeWriter<idl::RunControl>(), std::runtime_error);
  EXPECT_NO_THROW(monitor.MakeReader<idl::NodeStatus>());
}

TEST(RigSecurity, an_expired_identity_and_a_missing_file_are_refused_at_start) {
  const std::string expired = MakePki("expired", "--expired scas");
  rig::DdsNodeOptions o = Opt(test::ExtraTestDomain(), "scas", "scas");
  o.security_dir = expired;
  try {
    rig::DdsNode n(o);
    ADD_FAILURE() << "a participant with an expired certificate was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(expired + "/scas.pem expired on Jan  2 00:00:00 2020 GMT"), std::string::npos) << e.what();
  }
  o.security_dir = expired;
  o.security_role = "plant";  // the same directory's valid identity works
  EXPECT_NO_THROW(rig::DdsNode ok(o));

  const std::string missing = MakePki("missing");
  ASSERT_EQ(::unlink((missing + "/permissions-plant.smime").c_str()), 0);
  o.security_dir = missing;
  try {
    rig::DdsNode n(o);
    ADD_FAILURE() << "a participant started without its permissions file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing + "/permissions-plant.smime"), std::string::npos) << e.what();
  }
  o.security_role = "";
  try {
    rig::DdsNode n(o);
    ADD_FAILURE() << "a participant without a role started secure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("has no security role"), std::string::npos) << e.what();
  }
}

}  // namespace
