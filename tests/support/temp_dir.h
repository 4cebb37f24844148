#pragma once
// Shared test support: a fresh temporary directory per test, removed with its contents.

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace clearrig::test_support {

/// A fresh directory under $TMPDIR (or the system temporary directory), removed with its
/// contents on destruction. Not copyable.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "clearrig") {
    const char* base = std::getenv("TMPDIR");
    const std::filesystem::path root =
        base && *base ? std::filesystem::path(base) : std::filesystem::temp_directory_path();
    std::string tmpl = (root / (prefix + "-XXXXXX")).string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The directory.
  const std::string& path() const { return path_; }
  /// path/name inside the directory (not created).
  std::string File(const std::string& name) const { return path_ + "/" + name; }
  /// Writes `text` to `name` inside the directory; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = File(name);
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::string path_;
};

}  // namespace clearrig::test_support
