#pragma once
// Runs the real `clearance` executable as a child process and captures its output.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/temp_dir.h"

namespace clearance::test {

/// Path of the built `clearance` executable (CLEARANCE_EXE, set by CMake).
inline std::string ClearanceExe() { return CLEARANCE_EXE; }

/// Output and exit code of one command.
struct CommandResult {
  int exit_code = -1;   ///< process exit code (128 + signal when killed)
  std::string out;      ///< stdout
  std::string err;      ///< stderr
};

/// Runs `args` (a shell-quoted argument string) of the clearance executable.
inline CommandResult RunClearance(const std::string& args, const std::string& tmp) {
  const std::string out = tmp + "/stdout.txt", err = tmp + "/stderr.txt";
  const std::string cmd = ClearanceExe() + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

using TempDir = clearrig::test_support::TempDir;

}  // namespace clearance::test
