// Locating the DDS profile: flag, environment, compiled-in path, embedded copy.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "rig/dds_profile.h"

using namespace clearrig;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string SourceProfile() {
  const char* src = std::getenv("CLEARRIG_SOURCE_DIR");
  return std::string(src ? src : ".") + "/deploy/dds/profiles.xml";
}

TEST(DdsProfile, flag_wins_and_a_missing_file_throws) {
  ::unsetenv("CLEARRIG_DDS_PROFILE");
  EXPECT_EQ(rig::ResolveDdsProfilePath(SourceProfile()), SourceProfile());
  EXPECT_THROW(rig::ResolveDdsProfilePath("/nonexistent/profiles.xml"), std::runtime_error);
}

TEST(DdsProfile, environment_is_used_when_no_flag) {
  ::setenv("CLEARRIG_DDS_PROFILE", SourceProfile().c_str(), 1);
  EXPECT_EQ(rig::ResolveDdsProfilePath(), SourceProfile());
  ::setenv("CLEARRIG_DDS_PROFILE", "/nonexistent/x.xml", 1);
  EXPECT_THROW(rig::ResolveDdsProfilePath(), std::runtime_error);
  ::unsetenv("CLEARRIG_DDS_PROFILE");
}

TEST(DdsProfile, embedded_copy_equals_the_source_profile) {
  EXPECT_EQ(std::string(rig::EmbeddedDdsProfile()), Slurp(SourceProfile()));
}

}  // namespace
