#pragma once
// A child process started with posix_spawn: used to start rig-plant / rig-scas for a local rig
// and by the multi-process tests.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace clearrig::rig {

/// An owned child process. Movable, not copyable. The destructor kills (SIGKILL) and reaps a
/// child that is still running, so no test or campaign leaks processes.
class ChildProcess {
 public:
  ChildProcess() = default;
  /// Starts argv[0] (a path) with the given arguments and extra environment entries
  /// ("NAME=value", added to the current environment); with `stdout_to_stderr` the child's
  /// stdout is this process's stderr (a node's output must never mix into a driver's
  /// stdout document). Throws std::runtime_error on failure.
  static ChildProcess Spawn(const std::vector<std::string>& argv,
                            const std::vector<std::string>& extra_env = {}, bool stdout_to_stderr = false);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Process id (0 when none).
  pid_t pid() const { return pid_; }
  /// True while the child has not been reaped.
  bool running();
  /// Sends a signal; returns false when there is no child.
  bool Signal(int signo);
  /// Waits up to `timeout` for the child to exit; returns its exit code (128 + signal number
  /// when killed by a signal) or std::nullopt on timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  /// SIGTERM, wait up to `grace`, then SIGKILL; returns the exit code.
  int Stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

 private:
  explicit ChildProcess(pid_t pid) : pid_(pid) {}
  pid_t pid_ = 0;
  std::optional<int> exit_code_;
};

}  // namespace clearrig::rig
