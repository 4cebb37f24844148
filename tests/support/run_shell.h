#pragma once
// Shared test support: run a shell command (bounded by the caller, e.g. `timeout 90 ...`) and
// collect its stdout and exit code.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace clearrig::test_support {

/// Runs `cmd` with /bin/sh and returns its stdout; *exit_code receives its exit status (-1 when
/// it did not exit normally or could not be started).
inline std::string RunShell(const std::string& cmd, int* exit_code) {
  std::string out;
  *exit_code = -1;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace clearrig::test_support
