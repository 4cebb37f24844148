// A node's stdout carries nothing: Fast DDS's own messages go to stderr (its default consumer
// writes them to stdout, and a node's stdout is its driver's, where `clearance run --json`
// writes its document; a middleware error once landed inside the JSON a test parsed).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/dds/test_domain.h"
#include "tests/support/temp_dir.h"

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(RigNodeOutput, fast_dds_errors_go_to_stderr_never_to_stdout) {
  clearrig::test_support::TempDir dir("node-output");
  const std::string out = dir.path() + "/out", err = dir.path() + "/err";
  const char* src = std::getenv("CLEARRIG_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  // A default profile file that does not exist: Fast DDS logs "Error opening" while the node
  // goes on with its own profile and exits after 0.3 s idle.
  for (const char* node : {CLEARRIG_RIG_PLANT, CLEARRIG_RIG_SCAS}) {
    const std::string cmd = std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + dir.path() + "/none.xml " + node +
                            " --dds-profile " + src + "/deploy/dds/profiles.xml --domain " +
                            std::to_string(clearrig::test::TestDomain()) + " --idle-exit-s 0.3 >" + out + " 2>" + err;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_EQ(Slurp(out), "") << node;
    EXPECT_NE(Slurp(err).find("Error opening"), std::string::npos) << node << ": " << Slurp(err);
  }
}

}  // namespace
