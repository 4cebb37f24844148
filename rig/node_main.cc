#include "rig/node_main.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include <semaphore.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "rig/dds_security.h"
#include "rig/lab_network.h"

namespace clearrig::rig {
namespace {
std::atomic<bool> g_stop{false};
sem_t g_stop_posted;  // posted once per stop request: wakes the watchdog (sem_post is async-signal-safe)
void RequestStop() {
  g_stop = true;
  sem_post(&g_stop_posted);
}
void OnSignal(int) { RequestStop(); }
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
  std::string discovery_server, lab_peers, lab_interface;
  app.add_option("--discovery-server", discovery_server,
                 "lab: Fast DDS discovery servers IP:PORT[;IP:PORT] (else $CLEARRIG_DISCOVERY_SERVER)");
  app.add_option("--lab-peers", lab_peers,
                 "lab: static discovery, the other hosts' IP[,IP] (else $CLEARRIG_LAB_PEERS)");
  app.add_option("--lab-interface", lab_interface,
                 "lab: this host's lab address; UDP binds to it (else $CLEARRIG_LAB_INTERFACE)");
  std::string security_dir;
  app.add_option("--security", security_dir,
                 "DDS-Security: the directory of deploy/security/make-pki.sh (else $CLEARRIG_SECURITY_DIR; unset: plain DDS)");
  std::string trace_drop;
  if (std::string(name) == "rig-plant") {
    app.add_option("--inject-trace-drop", trace_drop,
                   "fault injection: never send trace block BLOCK of the first RUNS runs (0 or none: every run), "
                   "BLOCK[:RUNS] (else $CLEARRIG_INJECT_TRACE_DROP)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  opt.step_timeout = std::chrono::milliseconds(step_timeout_ms);
  try {
    ExportLabNetwork(discovery_server, lab_peers, lab_interface);
    ExportSecurityDir(security_dir);
    if (!SecurityDirFromEnvironment().empty())
      std::fprintf(stderr, "%s: DDS-Security on (%s)\n", name, SecurityDirFromEnvironment().c_str());
    const char* trace_drop_what = "--inject-trace-drop";
    if (trace_drop.empty() && std::string(name) == "rig-plant" && std::getenv("CLEARRIG_INJECT_TRACE_DROP") != nullptr) {
      trace_drop = std::getenv("CLEARRIG_INJECT_TRACE_DROP");
      trace_drop_what = "CLEARRIG_INJECT_TRACE_DROP";
    }
    if (!trace_drop.empty()) opt.trace_drop = ParseTraceDrop(trace_drop, trace_drop_what);
    if (opt.trace_drop.block >= 0)
      std::fprintf(stderr, "%s: fault injection: trace block %lld dropped in %s\n", name,
                   static_cast<long long>(opt.trace_drop.block),
                   opt.trace_drop.runs == 0 ? "every run" : ("the first " + std::to_string(opt.trace_drop.runs) + " run(s)").c_str());
    std::fprintf(stderr, "%s: DDS %s\n", name,
                 DescribeLabNetwork(LabNetworkFromEnvironment(), opt.dds.participant_profile).c_str());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
  opt.dds.name = opt.name;
  sem_init(&g_stop_posted, 0, 0);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (exit_with_parent) {
    // A node started by a local rig must not outlive it (e.g. when the driver is SIGKILLed).
    const pid_t parent = ::getppid();
    std::thread([parent] {
      while (!g_stop) {
        if (::getppid() != parent) RequestStop();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    }).detach();
  }
  // SIGTERM contract: the process is gone within 1 s in every state (docs/icd.md). The loops
  // check the flag at least every 50 ms; tearing the participant down can still block on a
  // killed peer's shared-memory port (Fast DDS 2.9, ~1 s per attempt), so a watchdog ends the
  // process 0.8 s after the request whatever it is doing. Nothing of a node's state outlives it.
  std::thread([name] {
    while (sem_wait(&g_stop_posted) != 0) {}  // EINTR: wait again
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    std::fprintf(stderr, "%s: still stopping 0.8 s after the request; exiting now\n", name);
    std::_Exit(0);
  }).detach();
  try {
    return run(opt, g_stop);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace clearrig::rig
