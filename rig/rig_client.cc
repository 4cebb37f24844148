#include "rig/rig_client.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <random>
#include <stdexcept>
#include <thread>

#include "clearance/util/log.h"
#include "rig/node_lifecycle.h"

namespace clearrig::rig {

using Clock = std::chrono::steady_clock;

namespace {
// Time this process itself did not run (SIGSTOP, a loaded host) is nobody's silence: after
// such a gap between two turns of a loop (a call), its silence and progress clocks start again.
class SelfStall {
 public:
  Clock::duration operator()() {
    const auto now = Clock::now();
    const auto gap = now - last_turn_;
    last_turn_ = now;
    return gap > std::chrono::milliseconds(500) ? gap : Clock::duration::zero();
  }

 private:
  Clock::time_point last_turn_ = Clock::now();
};
}  // namespace

RigClient::RigClient(const RigClientOptions& options) : opt_(options) {
  Reconnect();
  // Run ids unique per driver session: pid in the high bits, a counter below.
  next_run_ = (static_cast<uint64_t>(::getpid()) << 24) | (MonotonicNs() & 0xfff000ULL);
}

RigClient::~RigClient() = default;

void RigClient::Reconnect() {
  DdsNodeOptions d = opt_.dds;
  if (d.name == "clearrig") d.name = "clearrig-driver";
  // The driver's link (docs/icd.md): UDP only, so that a stall of this process (a loaded
  // workstation, SIGSTOP) or a node killed mid-write cannot leave it with a dead shared-memory
  // port; a lease that outlives a 3 s stall, so that the plant keeps waiting for it.
  d.shared_memory = false;
  if (d.lease.count() == 0) d.lease = kDriverLease;
  bus_.reset();  // the old participant leaves before the new one joins
  nodes_.clear();
  bus_ = std::make_unique<RigBus>(d, BusRole::kDriver);
  clearance::log::Info("rig driver: DDS " + bus_->node().network_description());
}

void RigClient::PollStatus() {
  StatusSample s;
  while (bus_->Take(s)) nodes_[s.node_id] = NodeView{s, Clock::now()};
}

void RigClient::SendControl(RunCommand cmd, uint64_t run_id) {
  ControlMsg m;
  m.run_id = run_id;
  m.command = cmd;
  m.command_seq = ++command_seq_;
  m.timestamp_ns = MonotonicNs();
  bus_->Publish(m);
}

bool RigClient::WaitForNodes(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    PollStatus();
    bool plant = false, scas = false;
    const auto now = Clock::now();
    for (const auto& [id, v] : nodes_) {
      const bool fresh = now - v.seen < std::chrono::seconds(2);
      const bool ok = fresh && std::string(v.status.message.data()) != "exiting";
      if (ok && v.status.kind == NodeKind::kPlant) plant = true;
      if (ok && v.status.kind == NodeKind::kScas) scas = true;
    }
    if (plant && scas) return true;
    if (Clock::now() > end || stopped()) return false;
    bus_->WaitStatus(std::chrono::milliseconds(20));
  }
}

bool RigClient::WaitForNodes(std::chrono::milliseconds timeout, uint32_t plant_id, uint32_t scas_id) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    PollStatus();
    auto up = [this](uint32_t id, NodeKind kind) {
      const auto it = nodes_.find(id);
      return it != nodes_.end() && it->second.status.kind == kind && NameOf(it->second.status.message) != "exiting";
    };
    if (up(plant_id, NodeKind::kPlant) && up(scas_id, NodeKind::kScas)) return true;
    if (Clock::now() > end || stopped()) return false;
    bus_->WaitStatus(std::chrono::milliseconds(20));
  }
}

void RigClient::ShutdownNodes() { SendControl(RunCommand::kShutdown, 0); }

std::string RigClient::AwaitReady(const RunConfig& config) {
  // Drain blocks of earlier runs.
  { TraceChunk t; while (bus_->Take(t)) {} }
  bus_->Publish(config);
  // Wait for both nodes READY with this run. The configuration is re-sent every second: a node
  // that (re)joined while discovery was incomplete may have missed it.
  const uint64_t run = config.run_id;
  auto ready_start = Clock::now();
  auto ready_end = ready_start + opt_.node_timeout;
  auto last_sent = Clock::now();
  SelfStall self_stall;
  for (;;) {
    if (stopped()) return ("interrupted (stop requested)");
    if (const auto gap = self_stall(); gap > Clock::duration::zero()) {
      ready_start = Clock::now();
      ready_end += gap;
    }
    if (Clock::now() - last_sent > std::chrono::seconds(1)) {
      bus_->Publish(config);
      last_sent = Clock::now();
    }
    PollStatus();
    bool plant = false, scas = false;
    std::string refused;
    for (const auto& [id, v] : nodes_) {
      const auto& st = v.status;
      if (st.state == NodeState::kFault && st.fault_code == 3 && Clock::now() - v.seen < std::chrono::seconds(1)) {
        refused = NameOf(st.message);
      }
      if (st.run_id != run || st.state != NodeState::kReady) continue;
      if (st.kind == NodeKind::kPlant) plant = true;
      if (st.kind == NodeKind::kScas) scas = true;
    }
    if (plant && scas) break;
    // A node whose kind has published no status for 2 s (nodes publish every 200 ms) is gone:
    // fail now rather than after the whole node timeout (a SCAS killed between two points).
    const auto now = Clock::now();
    bool plant_alive = false, scas_alive = false;
    for (const auto& [id, v] : nodes_) {
      if (now - v.seen > std::chrono::seconds(2) || NameOf(v.status.message) == "exiting") continue;
      plant_alive = plant_alive || v.status.kind == NodeKind::kPlant;
      scas_alive = scas_alive || v.status.kind == NodeKind::kScas;
    }
    if (now - ready_start > std::chrono::seconds(2) && (!plant_alive || !scas_alive)) {
      std::string last;  // what was last heard of each node
      for (const auto& [id, v] : nodes_) {
        char line[160];
        std::snprintf(line, sizeof(line), "%s%s %u %s '%s' %.1f s ago", last.empty() ? "" : ", ",
                      v.status.kind == NodeKind::kPlant ? "plant" : "scas", id, NodeStateName(v.status.state),
                      NameOf(v.status.message).c_str(), std::chrono::duration<double>(now - v.seen).count());
        last += line;
      }
      return (std::string(plant_alive ? "" : "plant ") + (scas_alive ? "" : "scas ") + "silent (no status for 2 s; " +
                   (last.empty() ? "none seen" : last) + ")");
    }
    if (Clock::now() > ready_end) {
      return (std::string(plant ? "" : "plant ") + (scas ? "" : "scas ") + "not ready" +
                   (refused.empty() ? "" : " (" + refused + ")"));
    }
    bus_->WaitStatus(std::chrono::milliseconds(20));
  }
  return "";
}

std::string RigClient::Configure(RunConfig& config) {
  config.run_id = ++next_run_;
  ValidateRunConfig(config);
  return AwaitReady(config);
}

void RigClient::Command(RunCommand cmd, uint64_t run_id) { SendControl(cmd, run_id); }

std::optional<NodeView> RigClient::WaitStatus(NodeKind kind, const std::function<bool(const StatusSample&)>& accept,
                                             std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    StatusSample s;
    while (bus_->Take(s)) {
      nodes_[s.node_id] = NodeView{s, Clock::now()};
      if (s.kind == kind && accept(s)) return nodes_[s.node_id];
    }
    if (Clock::now() > end || stopped()) return std::nullopt;
    bus_->WaitStatus(std::chrono::milliseconds(10));
  }
}

Recording RigClient::Fly(RunConfig config) {
  config.run_id = ++next_run_;
  ValidateRunConfig(config);
  Recording rec;
  rec.config = config;
  const uint64_t run = config.run_id;
  auto fault = [&](const std::string& why) {
    rec.outcome = RunOutcome::kRigFault;
    rec.message = why.rfind("rig fault", 0) == 0 ? why : "rig fault: " + why;
    SendControl(RunCommand::kAbort, run);
    return rec;
  };
  if (const std::string why = AwaitReady(config); !why.empty()) return fault(why);
  SendControl(RunCommand::kStart, run);
  const size_t frames = static_cast<size_t>((config.num_steps + static_cast<uint64_t>(config.frame_divider) - 1) /
                                            static_cast<uint64_t>(config.frame_divider));
  rec.sensors.reserve(frames);
  rec.actuators.reserve(frames);
  auto last_progress = Clock::now();
  TraceChunk chunk;
  uint64_t next_block = 0;
  bool last_block = false;      // the plant's final trace block arrived
  uint64_t traced_steps = 0;    // steps the plant had measured when it wrote the latest block
  uint64_t plant_step = 0;      // last step the plant's status reported
  bool plant_done = false;
  uint32_t plant_code = 0;
  std::string plant_msg;
  SelfStall self_stall;
  for (;;) {
    if (stopped()) return fault("interrupted (stop requested)");
    bool progressed = self_stall() > Clock::duration::zero();
    while (bus_->Take(chunk)) {
      if (chunk.run_id != run) continue;
      if (chunk.seq != next_block) {
        return fault("trace incomplete: block " + std::to_string(next_block) + " missing (got " + std::to_string(chunk.seq) +
                     "; frames from step " + std::to_string(rec.sensors.empty() ? 0 : rec.sensors.back().step + 1) + " on)");
      }
      if (chunk.invalid_frames > 0) {
        return fault("trace incomplete: block " + std::to_string(chunk.seq) + " holds " + std::to_string(chunk.invalid_frames) +
                     " invalid frames");
      }
      ++next_block;
      rec.sensors.insert(rec.sensors.end(), chunk.sensors.begin(), chunk.sensors.end());
      rec.actuators.insert(rec.actuators.end(), chunk.actuators.begin(), chunk.actuators.end());
      rec.pilots.insert(rec.pilots.end(), chunk.pilots.begin(), chunk.pilots.end());
      traced_steps = chunk.steps;
      last_block = chunk.last;
      progressed = true;
      if (opt_.trace_take_delay.count() > 0) std::this_thread::sleep_for(opt_.trace_take_delay);
    }
    StatusSample st;
    while (bus_->Take(st)) {
      nodes_[st.node_id] = NodeView{st, Clock::now()};
      // A plant stepping on counts as progress between trace blocks (32 frames can take seconds
      // at low real-time rates).
      if (st.kind == NodeKind::kPlant && st.run_id == run && st.step > plant_step) {
        plant_step = st.step;
        progressed = true;
      }
      if (st.kind == NodeKind::kPlant && st.run_id == run && st.state != NodeState::kRunning &&
          NameOf(st.message) != "configured" && NameOf(st.message) != "ready" && !plant_done) {
        plant_done = true;
        plant_code = st.fault_code;
        plant_msg = NameOf(st.message);
        if (plant_msg == "exiting") {  // its final run status was replaced by the exit's
          plant_code = 4;
          plant_msg = "plant exited mid-run";
        }
      }
    }
    if (progressed) last_progress = Clock::now();
    // The trace travels on another topic than status: the run is over when both the plant's
    // final status and its last block arrived (blocks still arriving count as progress).
    if (plant_done && (last_block || (plant_code != 0 && plant_code != 2))) break;  // a rig fault: no verdict anyway
    if (Clock::now() - last_progress > opt_.progress_timeout) {
      if (plant_done) {
        return fault("trace incomplete: blocks from " + std::to_string(next_block) + " on did not arrive within " +
                     std::to_string(opt_.progress_timeout.count()) + " ms of the plant's end (" +
                     std::to_string(rec.sensors.size()) + " sensor frames received)");
      }
      return fault("no frames for " + std::to_string(opt_.progress_timeout.count()) + " ms");
    }
    // Poll, do not wake per block: on 2 cores every wake-up of this process takes time from the
    // lockstep loop it only records (bench_rig, docs/benchmarks.md). Blocks queue meanwhile in
    // the keep-all histories (256 blocks in the reader, 256 in the plant's writer).
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (plant_code == kFaultScasSilent) {
    // The plant heard no answer: say what the SCAS last said of this run (its own fault, e.g. a
    // pilot command that never arrived, or nothing at all), after one status period.
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    PollStatus();
    std::string scas_said;
    for (const auto& [id, v] : nodes_) {
      if (v.status.kind != NodeKind::kScas) continue;
      char line[200];
      std::snprintf(line, sizeof(line), "%s%s %s '%s' at step %llu", scas_said.empty() ? "" : "; ",
                    v.status.run_id == run ? "in this run" : "not in this run", NodeStateName(v.status.state),
                    NameOf(v.status.message).c_str(), static_cast<unsigned long long>(v.status.step));
      scas_said += line;
    }
    plant_msg += " (SCAS status: " + (scas_said.empty() ? std::string("none heard") : scas_said) + ")";
  }
  // The one rule for a run's end (rig/recording.h), shared with the in-process rig.
  if (const std::string why = JudgeRunEnd(rec, plant_code, plant_msg, traced_steps); !why.empty()) return fault(why);
  return rec;
}

LocalRig::LocalRig(const LocalRigOptions& options) : opt_(options) {
  plant_ = Start(opt_.plant_exe, "rig-plant");
  if (opt_.start_scas) scas_ = Start(opt_.scas_exe, "rig-scas");
}

LocalRig::~LocalRig() { StopNodes(); }

void LocalRig::StopNodes() {
  // Both at once: each node exits within a second of SIGTERM, so the rig goes down in one.
  scas_.Signal(SIGTERM);
  plant_.Signal(SIGTERM);
  scas_.Stop();
  plant_.Stop();
}

ChildProcess LocalRig::Start(const std::string& exe, const std::string& name) {
  std::vector<std::string> argv = {exe, "--domain", std::to_string(opt_.dds.domain), "--name", name,
                                   "--exit-with-parent"};
  if (!opt_.dds.profile_path.empty()) {
    argv.push_back("--dds-profile");
    argv.push_back(opt_.dds.profile_path);
  }
  if (opt_.dds.security_dir && !opt_.dds.security_dir->empty()) {  // else the environment's, if any
    argv.push_back("--security");
    argv.push_back(*opt_.dds.security_dir);
  }
  if (opt_.realtime_priority) argv.push_back("--rt");
  return ChildProcess::Spawn(argv, {}, /*stdout_to_stderr=*/true);
}

namespace {
// Removes shared-memory ports/segments of dead Fast DDS processes (a crashed node's), using the
// Fast DDS tool when installed. Segments of live processes are never touched.
void CleanStaleShm() {
  if (::access("/usr/bin/fastdds", X_OK) != 0) return;
  try {
    ChildProcess c = ChildProcess::Spawn({"/bin/sh", "-c", "exec /usr/bin/fastdds shm clean >/dev/null 2>&1"});
    if (!c.Wait(std::chrono::milliseconds(5000))) c.Stop();
  } catch (const std::exception&) {
  }
}
}  // namespace

void LocalRig::Restart() {
  StopNodes();
  CleanStaleShm();
  plant_ = Start(opt_.plant_exe, "rig-plant");
  if (opt_.start_scas) scas_ = Start(opt_.scas_exe, "rig-scas");
}

std::string DefaultNodeExe(const std::string& name) {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    std::string self(buf, static_cast<size_t>(n));
    const std::string dir = self.substr(0, self.rfind('/'));
    for (const std::string& cand : {dir + "/" + name, dir + "/../rig/" + name, dir + "/../../rig/" + name}) {
      if (::access(cand.c_str(), X_OK) == 0) return cand;
    }
  }
#ifdef CLEARRIG_RIG_BIN_DIR
  const std::string built = std::string(CLEARRIG_RIG_BIN_DIR) + "/" + name;
  if (::access(built.c_str(), X_OK) == 0) return built;
#endif
  return name;
}

}  // namespace clearrig::rig
