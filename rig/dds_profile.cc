#include "rig/dds_profile.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace clearrig::rig {
namespace {

bool FileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string WriteEmbeddedOnce() {
  static std::once_flag once;
  static std::string path;
  static std::string error;
  std::call_once(once, [] {
    char tmpl[] = "/tmp/clearrig_profiles_XXXXXX.xml";
    int fd = ::mkstemps(tmpl, 4);
    if (fd < 0) {
      error = std::string("cannot create temporary DDS profile: ") + std::strerror(errno);
      return;
    }
    const char* xml = EmbeddedDdsProfile();
    size_t left = std::strlen(xml);
    while (left > 0) {
      ssize_t n = ::write(fd, xml, left);
      if (n <= 0) {
        error = "cannot write temporary DDS profile";
        ::close(fd);
        return;
      }
      xml += n;
      left -= static_cast<size_t>(n);
    }
    ::close(fd);
    path = tmpl;
    static std::string to_remove = path;
    std::atexit([] { ::unlink(to_remove.c_str()); });
  });
  if (path.empty()) throw std::runtime_error(error);
  return path;
}

}  // namespace

std::string ResolveDdsProfilePath(const std::string& flag) {
  if (!flag.empty()) {
    if (!FileExists(flag)) throw std::runtime_error("--dds-profile: no such file '" + flag + "'");
    return flag;
  }
  if (const char* env = std::getenv("CLEARRIG_DDS_PROFILE"); env != nullptr && *env != '\0') {
    if (!FileExists(env)) {
      throw std::runtime_error(std::string("CLEARRIG_DDS_PROFILE: no such file '") + env + "'");
    }
    return env;
  }
#ifdef CLEARRIG_DDS_PROFILE_PATH
  if (FileExists(CLEARRIG_DDS_PROFILE_PATH)) return CLEARRIG_DDS_PROFILE_PATH;
#endif
  return WriteEmbeddedOnce();
}

}  // namespace clearrig::rig
