// Participants made at once from several threads, each loading its own profile file: the rig
// stations start in parallel (clearance/cli/run_support.cc), and Fast DDS 2.9's XML profile
// manager has no lock of its own (rig::LockDdsProfiles). Unlocked, this heap-corrupted the
// process (a double free at exit); each node must come up with its own profile's name and
// make a writer and a reader from the profiles loaded meanwhile by the others.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "rig/dds_node.h"
#include "tests/dds/idl_samples.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;

namespace {

std::string SourceProfileText() {
  const char* src = std::getenv("CLEARRIG_SOURCE_DIR");
  std::ifstream f(std::string(src ? src : ".") + "/deploy/dds/profiles.xml");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The project's profile with every profile name suffixed (and no default profile), written to
// a file of its own: loading it adds a whole new set of entries to Fast DDS's maps.
std::string WriteRenamedProfile(const std::string& text, const std::string& suffix) {
  std::string out = std::regex_replace(text, std::regex("profile_name=\"([^\"]+)\""), "profile_name=\"$1" + suffix + "\"");
  out = std::regex_replace(out, std::regex(" is_default_profile=\"true\""), "");
  const std::string path = ::testing::TempDir() + "clearrig-profile-" + std::to_string(::getpid()) + suffix + ".xml";
  std::ofstream(path) << out;
  return path;
}

TEST(DdsConcurrent, nodes_made_at_once_each_load_their_own_profile) {
  const std::string text = SourceProfileText();
  ASSERT_NE(text.find("profile_name=\"clearrig_loopback\""), std::string::npos) << "source profile not found";
  // The standard profile first: the writers and readers below look their QoS up in it by topic
  // while the other threads add their files.
  rig::DdsNode first(rig::DdsNodeOptions{test::TestDomain(), "", rig::kLoopbackProfile, "concurrent-0"});
  using Control = decltype(test::SampleRunControl(1));
  constexpr int kRounds = 12, kThreads = 8;
  // A domain per thread, as each rig station has its own: participants of one process on one
  // domain exercise Fast DDS's intra-process delivery, whose teardown races are not ours.
  std::vector<int> domains;
  for (int k = 0; k < kThreads; ++k) domains.push_back(test::ExtraTestDomain());
  std::vector<std::string> files;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<std::string> names(kThreads), errors(kThreads);
    std::vector<std::thread> threads;
    std::atomic<int> ready{0};  // every thread starts its node at the same moment
    for (int k = 0; k < kThreads; ++k) {
      const std::string suffix = "-r" + std::to_string(round) + "t" + std::to_string(k);
      files.push_back(WriteRenamedProfile(text, suffix));
      threads.emplace_back([&, k, suffix, path = files.back()] {
        ready.fetch_add(1);
        while (ready.load() < kThreads) std::this_thread::yield();
        try {
          rig::DdsNodeOptions o{domains[k], path, std::string(rig::kLoopbackProfile) + suffix, "concurrent" + suffix};
          rig::DdsNode node(o);
          names[k] = node.participant()->get_qos().name().to_string();
          auto w = node.MakeWriter<Control>();
          auto r = node.MakeReader<Control>();
          if (!w || !r) errors[k] = "no writer or reader";
        } catch (const std::exception& e) {
          errors[k] = e.what();
        }
      });
    }
    for (auto& t : threads) t.join();
    for (int k = 0; k < kThreads; ++k) {
      EXPECT_EQ(errors[k], "") << "round " << round << " thread " << k;
      const std::string suffix = "-r" + std::to_string(round) + "t" + std::to_string(k);
      EXPECT_EQ(names[k], "concurrent" + suffix);
      // Every file's entries survived the others' loading.
      eprosima::fastdds::dds::DomainParticipantQos qos;
      auto lock = rig::LockDdsProfiles();
      EXPECT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                    std::string(rig::kLoopbackProfile) + suffix, qos),
                eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
          << "profile of round " << round << " thread " << k << " lost";
    }
  }
  for (const auto& f : files) std::remove(f.c_str());
}

}  // namespace
