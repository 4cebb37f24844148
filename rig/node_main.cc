#include "rig/node_main.h"

#include <csignal>
#include <iostream>
#include <thread>

#include <unistd.h>

#include <CLI/CLI.hpp>

namespace clearrig::rig {
namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int NodeMain(int argc, char** argv, const char* name, const char* description,
             int (*run)(const NodeOptions&, const std::atomic<bool>&)) {
  CLI::App app{description, name};
  NodeOptions opt;
  opt.name = name;
  int step_timeout_ms = 3000;
  app.add_option("--domain", opt.dds.domain, "DDS domain id (one per rig)")->check(CLI::Range(0, 232));
  app.add_option("--dds-profile", opt.dds.profile_path,
                 "DDS XML profile file (default: $CLEARRIG_DDS_PROFILE, the build's, the embedded one)");
  app.add_option("--dds-profile-name", opt.dds.participant_profile, "participant profile name");
  app.add_option("--name", opt.name, "node name shown in status");
  app.add_flag("--rt", opt.realtime_priority, "try SCHED_FIFO and mlockall");
  bool exit_with_parent = false;
  app.add_flag("--exit-with-parent", exit_with_parent, "exit when the parent process exits");
  app.add_option("--step-timeout-ms", step_timeout_ms, "lockstep: longest wait for an answer (ms)")
      ->check(CLI::Range(10, 600000));
  app.add_option("--idle-exit-s", opt.idle_exit_s, "exit after this long without commands (0 = never)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  opt.step_timeout = std::chrono::milliseconds(step_timeout_ms);
  opt.dds.name = opt.name;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (exit_with_parent) {
    // A node started by a local rig must not outlive it (e.g. when the driver is SIGKILLed).
    const pid_t parent = ::getppid();
    std::thread([parent] {
      while (!g_stop) {
        if (::getppid() != parent) g_stop = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }).detach();
  }
  try {
    return run(opt, g_stop);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace clearrig::rig
