#pragma once
// The driver side of the rig: configure the plant for a test point, wait for both nodes, fly,
// record the trace. Also LocalRig, which starts rig-plant and rig-scas as child processes.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "rig/child_process.h"
#include "rig/recording.h"
#include "rig/rig_bus.h"

namespace clearrig::rig {

/// Options of a RigClient. Plain struct.
struct RigClientOptions {
  DdsNodeOptions dds;                                   ///< domain, profile
  std::chrono::milliseconds node_timeout{10000};        ///< wait for both nodes READY
  std::chrono::milliseconds progress_timeout{5000};     ///< longest time without a new trace block or plant step
  const std::atomic<bool>* stop = nullptr;              ///< set (SIGTERM): every wait returns within ~20 ms
  /// Test hook: sleep this long after each trace block taken (a slow driver).
  std::chrono::microseconds trace_take_delay{0};
};

/// Last status seen from one node.
struct NodeView {
  StatusSample status;
  std::chrono::steady_clock::time_point seen;  ///< when it was received
};

/// The participant lease the driver announces: a driver stopped for up to 3 s is still
/// matched when it resumes; a dead one holds a lockstep plant at most this long.
inline constexpr std::chrono::milliseconds kDriverLease{5000};

/// Flies runs on a rig already on the DDS domain. Not copyable; one run at a time.
class RigClient {
 public:
  /// Creates the driver participant. Throws std::runtime_error.
  explicit RigClient(const RigClientOptions& options);
  ~RigClient();
  RigClient(const RigClient&) = delete;
  RigClient& operator=(const RigClient&) = delete;

  /// Waits until a plant and a SCAS node are on the domain (status seen, not faulted), up to
  /// `timeout`. Returns false on timeout or stop.
  bool WaitForNodes(std::chrono::milliseconds timeout);
  /// As above, but for these node ids (the pids of a plant and a SCAS just started): after a
  /// restart the dead nodes' last statuses are still fresh and would satisfy the plain wait.
  bool WaitForNodes(std::chrono::milliseconds timeout, uint32_t plant_id, uint32_t scas_id);
  /// Flies one run: publishes `config` (run_id replaced by a fresh one), waits for both nodes
  /// READY, starts, records every frame until the plant reports the end. The recording is
  /// complete or the outcome is kRigFault: every trace block from 0 to the last, every frame of
  /// every step the plant flew with its answer and pilot command (TraceGaps). A silent node, a
  /// refused configuration, a stalled run, an incomplete trace or a stop gives kRigFault (never
  /// throws for those); throws std::invalid_argument for an invalid configuration.
  Recording Fly(RunConfig config);
  /// The first part of Fly: publishes `config` with a fresh run id (written into `config`) and
  /// waits until plant and SCAS are READY for it. Returns "" or why not (a rig fault's text).
  /// Throws std::invalid_argument for an invalid configuration. For the conformance kit, which
  /// drives the nodes step by step (rig/conformance.h).
  std::string Configure(RunConfig& config);
  /// Publishes control command `cmd` for `run_id` (0: any run).
  void Command(RunCommand cmd, uint64_t run_id);
  /// Takes statuses until one of node kind `kind` satisfies `accept` (returned) or `timeout`.
  std::optional<NodeView> WaitStatus(NodeKind kind, const std::function<bool(const StatusSample&)>& accept,
                                     std::chrono::milliseconds timeout);
  /// Asks every node to exit (CMD_SHUTDOWN).
  void ShutdownNodes();
  /// Replaces the driver's DDS participant with a new one (new GUID, ports, matches) and
  /// forgets the nodes seen. After nodes were killed and restarted the old participant can
  /// stay deaf to the new ones for the rest of its life (docs/icd.md "The driver's link").
  void Reconnect();
  /// True once the stop flag of the options is set.
  bool stopped() const { return opt_.stop != nullptr && opt_.stop->load(); }
  /// Last status per node id.
  std::map<uint32_t, NodeView> nodes() const { return nodes_; }

 private:
  void PollStatus();
  std::string AwaitReady(const RunConfig& config);  // publish config, wait both READY; "" or why not
  void SendControl(RunCommand cmd, uint64_t run_id);

  RigClientOptions opt_;
  std::unique_ptr<RigBus> bus_;
  std::map<uint32_t, NodeView> nodes_;
  uint64_t next_run_ = 0;
  uint64_t command_seq_ = 0;
};

/// Paths and options of a local rig (rig-plant + rig-scas started by this process).
struct LocalRigOptions {
  std::string plant_exe;   ///< path of rig-plant
  std::string scas_exe;    ///< path of rig-scas
  DdsNodeOptions dds;      ///< domain and profile passed to both
  bool realtime_priority = false;  ///< pass --rt
  bool start_scas = true;          ///< false: the plant only (a SCAS of someone else's attaches)
};

/// rig-plant and rig-scas as child processes; stopped (SHUTDOWN, then SIGTERM/SIGKILL) on
/// destruction. Not copyable.
class LocalRig {
 public:
  /// Starts both nodes. Throws std::runtime_error when an executable cannot be started.
  explicit LocalRig(const LocalRigOptions& options);
  ~LocalRig();
  LocalRig(const LocalRig&) = delete;
  LocalRig& operator=(const LocalRig&) = delete;

  /// Stops both nodes and starts both afresh (stale shared-memory segments cleaned first), so
  /// no survivor keeps matches or state from a dead or wedged peer.
  void Restart();
  ChildProcess& plant() { return plant_; }  ///< the plant process
  ChildProcess& scas() { return scas_; }    ///< the SCAS process (not running without start_scas)

 private:
  ChildProcess Start(const std::string& exe, const std::string& name);
  void StopNodes();  // SIGTERM to both, then wait (SIGKILL after the grace)
  LocalRigOptions opt_;
  ChildProcess plant_, scas_;
};

/// Default paths of rig-plant / rig-scas: next to the running executable, else the build tree
/// (compiled in), else the bare name.
std::string DefaultNodeExe(const std::string& name);

}  // namespace clearrig::rig
