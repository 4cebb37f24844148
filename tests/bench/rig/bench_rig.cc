// bench_rig (issue 9, performance). In one run, on one machine:
//  1. lockstep: steps per second and per-step round trip (sensor frame k written -> next sensor
//     frame written, i.e. plant -> SCAS -> plant plus one plant step) of the real rig (rig-plant
//     and rig-scas child processes, QTW point, RigClient::Fly recording every frame), side by
//     side with a bare Fast DDS ping-pong of the same types and QoS on the same loopback profile
//     (bench_rig_peer) and a bare pipe ping-pong between two processes (the OS floor);
//  2. real time at 500 Hz and 1 kHz: rig-plant's wake-up lateness p50/p99 (its StatusSample)
//     against a bare clock_nanosleep absolute-deadline loop in this process.
// Every DDS participant is created from the project's loopback profile (DdsNode) on a domain
// derived from the pid. Counts and durations are bounded (flags).
//
// Across a lab network (issue 25, tests/bench/lab/bench_lab.sh): --plant-prefix, --scas-prefix
// and --peer-prefix start rig-plant, rig-scas and bench_rig_peer through a command that must
// exec them (e.g. "deploy/lab/netns-lab.sh exec plant": another network namespace with its lab
// settings); this process, the driver and the ping side, takes its own lab settings from the
// environment (DdsNode, rig/lab_network.h). The nodes are checked to be the spawned pids, and
// each node's packets per step on its namespace's interfaces are reported (/proc/PID/net/dev),
// so a "network" figure that never touched the network shows.
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/dds_node.h"
#include "rig/loop_stats.h"
#include "rig/inprocess_rig.h"
#include "rig/rig_client.h"
#include "rig/test_point.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;
using Clock = std::chrono::steady_clock;

namespace {

int64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// p50 / p99 / mean of a sample set (us).
struct Quantiles {
  double p50_us = 0, p99_us = 0, mean_us = 0;
};
Quantiles Summarise(std::vector<double> ns) {
  Quantiles q;
  if (ns.empty()) return q;
  std::sort(ns.begin(), ns.end());
  auto at = [&](double f) { return ns[std::min(ns.size() - 1, static_cast<size_t>(f * static_cast<double>(ns.size() - 1) + 0.5))]; };
  double sum = 0;
  for (double v : ns) sum += v;
  q.p50_us = at(0.5) / 1e3;
  q.p99_us = at(0.99) / 1e3;
  q.mean_us = sum / static_cast<double>(ns.size()) / 1e3;
  return q;
}

/// Packets (received + sent) of the network namespace a process is in, from /proc/PID/net/dev:
/// on its loopback and on every other interface (in a lab namespace: its lab link).
struct NetPackets {
  uint64_t lo = 0, other = 0;
  bool ok = false;  ///< false: the file could not be read
};
NetPackets ReadNetPackets(pid_t pid) {
  NetPackets n;
  std::ifstream f("/proc/" + std::to_string(pid) + "/net/dev");
  std::string line;
  std::getline(f, line);  // two header lines
  std::getline(f, line);
  while (std::getline(f, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    std::istringstream in(line.substr(colon + 1));
    uint64_t v[10] = {};
    for (uint64_t& x : v) in >> x;  // rx bytes packets errs drop fifo frame compressed multicast, tx bytes packets
    const uint64_t packets = v[1] + v[9];
    (name == "lo" ? n.lo : n.other) += packets;
    n.ok = true;
  }
  return n;
}
/// Packets per unit (step, round trip) between two readings; {-1, -1} when either failed.
std::pair<double, double> PacketsPer(const NetPackets& a, const NetPackets& b, double units) {
  if (!a.ok || !b.ok || units <= 0) return {-1, -1};
  return {static_cast<double>(b.other - a.other) / units, static_cast<double>(b.lo - a.lo) / units};
}
/// The network namespace of a process ("net:[4026531840]"), or "?".
std::string NetNamespace(pid_t pid) {
  char buf[64] = {};
  const std::string link = "/proc/" + std::to_string(pid) + "/ns/net";
  const ssize_t n = ::readlink(link.c_str(), buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string("?");
}
/// The command name of a process, or "?".
std::string Comm(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/comm");
  std::string c;
  return std::getline(f, c) ? c : std::string("?");
}

/// Words of a command prefix split at spaces ("deploy/lab/netns-lab.sh exec plant" -> 3
/// words; no quoting: a path with a space cannot be given). Empty: no prefix.
std::vector<std::string> SplitWords(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}
/// `prefix` then `argv`.
std::vector<std::string> Prefixed(const std::vector<std::string>& prefix, const std::vector<std::string>& argv) {
  std::vector<std::string> out = prefix;
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

/// One ping-pong measurement: round trips per second and round-trip latency.
struct PingPong {
  double per_s = 0;
  Quantiles rtt;
  /// The peer's namespace packets per round trip (other interfaces, loopback); -1: not read.
  std::pair<double, double> peer_packets{-1, -1};
  std::string peer_netns;  ///< the peer's network namespace
};

// ---- pipe ping-pong --------------------------------------------------------------------------

bool WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}
bool ReadAll(int fd, char* p, size_t n) {
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<size_t>(r);
  }
  return true;
}

/// Two processes (fork) exchange `ping_bytes` / `pong_bytes` over two pipes, `n` times.
/// Must run before any DDS participant exists (fork of a multi-threaded process).
PingPong PipePingPong(size_t n, size_t ping_bytes, size_t pong_bytes) {
  int to_child[2], to_parent[2];
  if (::pipe(to_child) != 0 || ::pipe(to_parent) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(to_child[1]);
    ::close(to_parent[0]);
    std::vector<char> in(ping_bytes), out(pong_bytes, 'a');
    while (ReadAll(to_child[0], in.data(), in.size())) {
      std::memcpy(out.data(), in.data(), std::min(in.size(), out.size()));
      if (!WriteAll(to_parent[1], out.data(), out.size())) break;
    }
    ::_exit(0);
  }
  ::close(to_child[0]);
  ::close(to_parent[1]);
  std::vector<char> ping(ping_bytes, 'p'), pong(pong_bytes);
  std::vector<double> rtt;
  rtt.reserve(n);
  const size_t warm = std::min<size_t>(1000, n / 10);
  int64_t start = 0;
  for (size_t k = 0; k < n + warm; ++k) {
    if (k == warm) start = NowNs();
    std::memcpy(ping.data(), &k, sizeof(k));
    const int64_t t0 = NowNs();
    if (!WriteAll(to_child[1], ping.data(), ping.size()) || !ReadAll(to_parent[0], pong.data(), pong.size())) {
      throw std::runtime_error("pipe ping-pong broken");
    }
    if (k >= warm) rtt.push_back(static_cast<double>(NowNs() - t0));
  }
  const double s = static_cast<double>(NowNs() - start) / 1e9;
  ::close(to_child[1]);
  ::close(to_parent[0]);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return {static_cast<double>(n) / s, Summarise(rtt), {-1, -1}, ""};
}

// ---- bare clock_nanosleep loop --------------------------------------------------------------

struct JitterFigures {
  double p50_us = 0, p99_us = 0;
  uint64_t loops = 0, late = 0, overruns = 0;
};

/// The plant's absolute-deadline loop without any work: lateness = wake-up - deadline. With
/// `slack_1ns` the thread's timer slack is 1 ns during the loop (as rig-plant in real time),
/// else the default (50 us for SCHED_OTHER).
JitterFigures BareSleepLoop(double rate_hz, double seconds, bool slack_1ns) {
  const int slack_before = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  if (slack_1ns) prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
  const int64_t period_ns = static_cast<int64_t>(1e9 / rate_hz);
  const auto loops = static_cast<uint64_t>(rate_hz * seconds);
  rig::LoopStats stats(static_cast<size_t>(loops));
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (uint64_t i = 0; i < loops; ++i) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    stats.Record((now.tv_sec - next.tv_sec) * 1000000000LL + (now.tv_nsec - next.tv_nsec), period_ns);
  }
  prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(slack_before), 0, 0, 0);
  return {stats.Quantile(0.5) / 1e3, stats.Quantile(0.99) / 1e3, stats.loops(), stats.late(), stats.overruns()};
}

// ---- bare Fast DDS ping-pong ----------------------------------------------------------------

/// SensorFrame ping on clearrig/bench/ping, ActuatorFrame pong from bench_rig_peer, `n` times.
/// Waits exactly like rig-plant's lockstep wait (Take until empty, else Reader::Wait).
/// With `prefix` the peer is started through it (another namespace; the prefix must exec).
PingPong DdsPingPong(int domain, size_t n, const std::vector<std::string>& prefix = {}) {
  rig::ChildProcess peer =
      rig::ChildProcess::Spawn(Prefixed(prefix, {CLEARRIG_BENCH_PEER, std::to_string(domain), "120"}));
  rig::DdsNode node({domain, "", rig::kLoopbackProfile, "bench_rig"});
  auto ping = node.MakeWriter<idl::SensorFrame>("clearrig/bench/ping");
  auto pong = node.MakeReader<idl::ActuatorFrame>("clearrig/bench/pong");
  if (!ping->WaitForMatched(1, std::chrono::seconds(15)) || !pong->WaitForMatched(1, std::chrono::seconds(15))) {
    throw std::runtime_error("bench_rig_peer not matched");
  }
  idl::SensorFrame s;
  idl::ActuatorFrame a;
  s.run_id(1);
  s.num_outputs(7);
  auto exchange = [&](uint64_t k, std::chrono::milliseconds timeout) {
    s.step(k);
    s.timestamp_ns(static_cast<uint64_t>(NowNs()));
    ping->Write(s);
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      while (pong->Take(a)) {
        if (a.step() == k) return true;
      }
      if (Clock::now() > deadline) return false;
      pong->Wait(std::chrono::milliseconds(50));
    }
  };
  // Handshake: both directions matched on both sides once one answer came back.
  uint64_t k = 0;
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) up = exchange(k++, std::chrono::milliseconds(100));
  if (!up) throw std::runtime_error("bench_rig_peer never answered");
  for (int i = 0; i < 1000; ++i) exchange(k++, std::chrono::seconds(3));  // warm-up
  std::vector<double> rtt;
  rtt.reserve(n);
  const NetPackets net0 = ReadNetPackets(peer.pid());
  const int64_t start = NowNs();
  for (size_t i = 0; i < n; ++i) {
    const int64_t t0 = NowNs();
    if (!exchange(k++, std::chrono::seconds(3))) throw std::runtime_error("DDS ping-pong: answer lost");
    rtt.push_back(static_cast<double>(NowNs() - t0));
  }
  const double sec = static_cast<double>(NowNs() - start) / 1e9;
  const NetPackets net1 = ReadNetPackets(peer.pid());
  PingPong result{static_cast<double>(n) / sec, Summarise(rtt), PacketsPer(net0, net1, static_cast<double>(n)),
                  NetNamespace(peer.pid())};
  s.step(std::numeric_limits<uint64_t>::max());
  ping->Write(s);
  if (!peer.Wait(std::chrono::milliseconds(3000))) peer.Stop();
  return result;
}

// ---- the rig ------------------------------------------------------------------------------

/// QTW at tilt 15 deg with the baseline gains, pitch step 0.05 rad at 0.1 s (as the rig tests).
rig::RunConfig QtwPoint(uint64_t steps, rig::StepMode mode, double rate_hz) {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "baseline");
  const auto* pi = dynamic_cast<const clearance::models::PiRateScas*>(scas.get());
  if (pi == nullptr) throw std::runtime_error("qtw baseline is not a PI+rate law");
  rig::RunConfig c = rig::PointConfig(*model, *pi, model->OperatingPoint("15"), "15");
  c.mode = mode;
  c.plant_rate_hz = rate_hz;
  c.frame_divider = 1;
  c.num_steps = steps;
  c.manoeuvre.kind = rig::ManoeuvreKind::kPitchStep;
  c.manoeuvre.amplitude_rad = 0.05;
  c.manoeuvre.start_s = 0.1;
  return c;
}

/// CPU time (user + system, s) of process `pid` (all threads), from /proc/PID/stat.
double ProcessCpuS(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(f, line);
  const size_t rp = line.rfind(')');
  if (rp == std::string::npos) return 0;
  std::istringstream in(line.substr(rp + 2));
  std::string field;
  double ut = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (ut + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}
/// Voluntary + involuntary context switches of all threads of `pid`.
uint64_t ContextSwitches(pid_t pid) {
  uint64_t total = 0;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return 0;
  while (dirent* e = ::readdir(d)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream f(dir + "/" + e->d_name + "/status");
    std::string line;
    while (std::getline(f, line)) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 || line.rfind("nonvoluntary_ctxt_switches:", 0) == 0) {
        total += std::stoull(line.substr(line.find(':') + 1));
      }
    }
  }
  ::closedir(d);
  return total;
}
/// CPU time (s) the whole machine spent in softirq (/proc/stat): where the kernel's network
/// receive path (veth, bridge, UDP) runs, often not charged to any process.
double MachineSoftirqS() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  uint64_t v[7] = {};  // user nice system idle iowait irq softirq
  f >> cpu;
  for (uint64_t& x : v) f >> x;
  return cpu == "cpu" ? static_cast<double>(v[6]) / static_cast<double>(::sysconf(_SC_CLK_TCK)) : 0.0;
}
double SelfCpuS() {
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
}

struct LockstepFigures {
  double wall_s = 0;          // RigClient::Fly, configuration to last frame
  double steps_per_s = 0;     // (N - 1) / (last - first sensor frame write time)
  Quantiles cycle;            // sensor frame k write -> sensor frame k+1 write
  Quantiles to_scas;          // sensor frame k write -> actuator frame k write
  double cpu_ms_per_kstep[3] = {0, 0, 0};  // plant, scas, driver
  double ctx_per_step[3] = {0, 0, 0};      // context switches per step: plant, scas, driver
  // Packets per step of the plant's and the SCAS's namespace: {other interfaces, loopback}.
  std::pair<double, double> packets_per_step[2] = {{-1, -1}, {-1, -1}};
  double softirq_ms_per_kstep = 0;  // the whole machine's softirq CPU per 1000 steps
  bool complete = false;
};

/// rig-plant and rig-scas: a LocalRig's children (the default), or, with command prefixes,
/// started through them with the arguments LocalRig gives (another namespace per node).
class BenchNodes {
 public:
  BenchNodes(int domain, const std::vector<std::string>& plant_prefix, const std::vector<std::string>& scas_prefix) {
    if (plant_prefix.empty() && scas_prefix.empty()) {
      rig::LocalRigOptions lo;
      lo.plant_exe = CLEARRIG_RIG_PLANT;
      lo.scas_exe = CLEARRIG_RIG_SCAS;
      lo.dds.domain = domain;
      local_ = std::make_unique<rig::LocalRig>(lo);
      return;
    }
    auto args = [&](const char* exe, const char* name) {
      return std::vector<std::string>{exe, "--domain", std::to_string(domain), "--name", name, "--exit-with-parent"};
    };
    plant_ = rig::ChildProcess::Spawn(Prefixed(plant_prefix, args(CLEARRIG_RIG_PLANT, "rig-plant")), {}, true);
    scas_ = rig::ChildProcess::Spawn(Prefixed(scas_prefix, args(CLEARRIG_RIG_SCAS, "rig-scas")), {}, true);
  }
  /// True when the nodes were started through prefixes.
  bool prefixed() const { return local_ == nullptr; }
  pid_t plant_pid() { return local_ ? local_->plant().pid() : plant_.pid(); }  ///< the plant process
  pid_t scas_pid() { return local_ ? local_->scas().pid() : scas_.pid(); }     ///< the SCAS process
  /// After ShutdownNodes: waits for prefixed nodes to exit (SIGTERM, then SIGKILL after 3 s).
  void Stop() {
    if (local_) return;  // LocalRig stops its nodes on destruction
    for (rig::ChildProcess* c : {&plant_, &scas_}) {
      if (!c->Wait(std::chrono::milliseconds(3000))) c->Stop();
    }
  }

 private:
  std::unique_ptr<rig::LocalRig> local_;
  rig::ChildProcess plant_, scas_;
};

LockstepFigures FlyLockstep(rig::RigClient& client, BenchNodes& nodes, uint64_t steps, rig::Recording* keep) {
  const rig::RunConfig c = QtwPoint(steps, rig::StepMode::kLockstep, 1000.0);
  const pid_t pids[3] = {nodes.plant_pid(), nodes.scas_pid(), ::getpid()};
  NetPackets net0[2], net1[2];
  for (int i = 0; i < 2; ++i) net0[i] = ReadNetPackets(pids[i]);
  const double softirq0 = MachineSoftirqS();
  double cpu0[3], cpu1[3];
  uint64_t cs0[3], cs1[3];
  for (int i = 0; i < 3; ++i) {
    cpu0[i] = i == 2 ? SelfCpuS() : ProcessCpuS(pids[i]);
    cs0[i] = ContextSwitches(pids[i]);
  }
  const auto t0 = Clock::now();
  rig::Recording rec = client.Fly(c);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  for (int i = 0; i < 3; ++i) {
    cpu1[i] = i == 2 ? SelfCpuS() : ProcessCpuS(pids[i]);
    cs1[i] = ContextSwitches(pids[i]);
  }
  for (int i = 0; i < 2; ++i) net1[i] = ReadNetPackets(pids[i]);
  const double softirq1 = MachineSoftirqS();
  LockstepFigures f;
  f.wall_s = wall;
  f.softirq_ms_per_kstep = (softirq1 - softirq0) * 1e3 / (static_cast<double>(steps) / 1e3);
  for (int i = 0; i < 2; ++i) f.packets_per_step[i] = PacketsPer(net0[i], net1[i], static_cast<double>(steps));
  f.complete = rec.outcome == rig::RunOutcome::kCompleted && rec.sensors.size() == steps && rec.actuators.size() == steps;
  if (!f.complete) {
    std::fprintf(stderr, "lockstep run incomplete: %s (%zu sensors, %zu actuators)\n", rec.message.c_str(),
                 rec.sensors.size(), rec.actuators.size());
    return f;
  }
  std::vector<double> cycle, to_scas;
  for (size_t k = 0; k + 1 < rec.sensors.size(); ++k) {
    cycle.push_back(static_cast<double>(rec.sensors[k + 1].timestamp_ns - rec.sensors[k].timestamp_ns));
  }
  for (size_t k = 0; k < rec.sensors.size(); ++k) {
    to_scas.push_back(static_cast<double>(rec.actuators[k].timestamp_ns) - static_cast<double>(rec.sensors[k].timestamp_ns));
  }
  f.steps_per_s = static_cast<double>(steps - 1) /
                  (static_cast<double>(rec.sensors.back().timestamp_ns - rec.sensors.front().timestamp_ns) / 1e9);
  f.cycle = Summarise(cycle);
  f.to_scas = Summarise(to_scas);
  for (int i = 0; i < 3; ++i) {
    f.cpu_ms_per_kstep[i] = (cpu1[i] - cpu0[i]) * 1e3 / (static_cast<double>(steps) / 1e3);
    f.ctx_per_step[i] = static_cast<double>(cs1[i] - cs0[i]) / static_cast<double>(steps);
  }
  if (keep != nullptr) *keep = std::move(rec);
  return f;
}

struct RealtimeFigures {
  JitterFigures plant;        // rig-plant's own StatusSample
  Quantiles frame_period_dev; // |sensor write interval - period| seen by the driver
  bool complete = false;
};

RealtimeFigures FlyRealtime(rig::RigClient& client, double rate_hz, double seconds) {
  const auto steps = static_cast<uint64_t>(rate_hz * seconds);
  const rig::Recording rec = client.Fly(QtwPoint(steps, rig::StepMode::kRealtime, rate_hz));
  RealtimeFigures f;
  f.complete = rec.outcome == rig::RunOutcome::kCompleted && rec.sensors.size() == steps;
  for (const auto& [id, v] : client.nodes()) {
    if (v.status.kind == rig::NodeKind::kPlant && v.status.run_id == rec.config.run_id) {
      f.plant = {v.status.jitter_p50_ns / 1e3, v.status.jitter_p99_ns / 1e3, v.status.loops, v.status.late_loops,
                 v.status.overruns};
    }
  }
  const double period_ns = 1e9 / rate_hz;
  std::vector<double> dev;
  for (size_t k = 0; k + 1 < rec.sensors.size(); ++k) {
    dev.push_back(std::abs(static_cast<double>(rec.sensors[k + 1].timestamp_ns - rec.sensors[k].timestamp_ns) - period_ns));
  }
  f.frame_period_dev = Summarise(dev);
  if (!f.complete) std::fprintf(stderr, "real-time run at %.0f Hz incomplete: %s\n", rate_hz, rec.message.c_str());
  return f;
}

std::string LoadAvg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ClearRig rig benchmark (issue 9): lockstep throughput/latency vs bare DDS and pipe; real-time jitter",
               "bench_rig"};
  uint64_t steps = 20000;
  int reps = 3;
  size_t pings = 20000;
  double rt_seconds = 3.0;
  bool no_rt = false;
  app.add_option("--steps", steps, "lockstep steps per rig run")->check(CLI::Range(100, 1000000));
  app.add_option("--reps", reps, "lockstep rig runs (the median run is reported)")->check(CLI::Range(1, 20));
  app.add_option("--pings", pings, "round trips of each bare ping-pong")->check(CLI::Range(100, 1000000));
  app.add_option("--rt-seconds", rt_seconds, "duration of each real-time measurement (s)")->check(CLI::Range(0.5, 30.0));
  app.add_flag("--no-rt", no_rt, "skip the real-time jitter part");
  std::string plant_prefix, scas_prefix, peer_prefix, figures_path;
  bool no_inprocess = false;
  app.add_option("--plant-prefix", plant_prefix,
                 "start rig-plant through this command, words split at spaces, which must exec it "
                 "(e.g. \"deploy/lab/netns-lab.sh exec plant\"); default: a local child");
  app.add_option("--scas-prefix", scas_prefix, "the same for rig-scas (e.g. \"deploy/lab/netns-lab.sh exec fc\")");
  app.add_option("--peer-prefix", peer_prefix, "the same for bench_rig_peer of the bare Fast DDS ping-pong");
  app.add_option("--figures", figures_path, "also write the figures as NAME VALUE lines to this file");
  app.add_flag("--no-inprocess", no_inprocess, "skip the in-process transport part");
  CLI11_PARSE(app, argc, argv);

  const int domain = test::TestDomain();
  std::printf("bench_rig: domain %d, loadavg at start %s, %ld CPUs\n", domain, LoadAvg().c_str(),
              ::sysconf(_SC_NPROCESSORS_ONLN));
  const size_t ping_bytes = idl::SensorFrame::getMaxCdrSerializedSize();
  const size_t pong_bytes = idl::ActuatorFrame::getMaxCdrSerializedSize();

  // Before any DDS participant: fork-based pipe ping-pong and the bare sleep loops.
  const PingPong pipe = PipePingPong(pings, ping_bytes, pong_bytes);
  JitterFigures bare[2], bare_default_slack[2];
  const double rates[2] = {500.0, 1000.0};
  if (!no_rt) {
    for (int i = 0; i < 2; ++i) {
      bare[i] = BareSleepLoop(rates[i], rt_seconds, true);
      bare_default_slack[i] = BareSleepLoop(rates[i], rt_seconds, false);
    }
  }
  const PingPong dds = DdsPingPong(domain, pings, SplitWords(peer_prefix));

  BenchNodes nodes(domain, SplitWords(plant_prefix), SplitWords(scas_prefix));
  rig::RigClientOptions co;
  co.dds.domain = domain;
  rig::RigClient client(co);
  // Started through a prefix, the nodes must be the spawned processes (node id = pid): the CPU,
  // context-switch and packet figures read their /proc entries.
  const bool seen = nodes.prefixed()
                        ? client.WaitForNodes(std::chrono::seconds(20), static_cast<uint32_t>(nodes.plant_pid()),
                                              static_cast<uint32_t>(nodes.scas_pid()))
                        : client.WaitForNodes(std::chrono::seconds(15));
  if (!seen) {
    std::fprintf(stderr, "rig nodes not seen%s\n",
                 nodes.prefixed() ? " with the spawned pids within 20 s (does each prefix exec its command?)" : "");
    return 1;
  }
  std::printf("bench_rig: network namespaces: driver %s, rig-plant %s (pid %d, %s), rig-scas %s (pid %d, %s), "
              "bench_rig_peer %s\n",
              NetNamespace(::getpid()).c_str(), NetNamespace(nodes.plant_pid()).c_str(), static_cast<int>(nodes.plant_pid()),
              Comm(nodes.plant_pid()).c_str(), NetNamespace(nodes.scas_pid()).c_str(), static_cast<int>(nodes.scas_pid()),
              Comm(nodes.scas_pid()).c_str(), dds.peer_netns.c_str());
  FlyLockstep(client, nodes, 2000, nullptr);  // warm-up (discovery, first-run allocations)
  std::vector<LockstepFigures> runs;
  rig::Recording first, other;
  bool identical = true;
  for (int r = 0; r < reps; ++r) {
    runs.push_back(FlyLockstep(client, nodes, steps, r == 0 ? &first : &other));
    if (!runs.back().complete) return 1;
    if (r > 0) identical = identical && rig::BitIdentical(first, other);
  }
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return runs[a].steps_per_s < runs[b].steps_per_s; });
  const LockstepFigures& rig_fig = runs[order[order.size() / 2]];

  // The in-process transport (mode inprocess): the same run, the plant and SCAS node loops on the
  // in-process bus in this thread; wall time of InProcessRunPort::Fly including its setup (ZOH
  // discretisation) and the judging of the trace, median.
  std::vector<double> inproc_rate;
  bool inproc_identical = true;
  if (!no_inprocess) {
    rig::InProcessRunPort port;
    const rig::RunConfig c = QtwPoint(steps, rig::StepMode::kLockstep, 1000.0);
    for (int r = 0; r < std::max(reps, 5); ++r) {
      const auto t0 = Clock::now();
      const rig::Recording rec = port.Fly(c);
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      inproc_rate.push_back(static_cast<double>(steps) / wall);
      inproc_identical = inproc_identical && rec.outcome == rig::RunOutcome::kCompleted && rig::BitIdentical(rec, first);
    }
    std::sort(inproc_rate.begin(), inproc_rate.end());
  }
  const double inproc = inproc_rate.empty() ? 0.0 : inproc_rate[inproc_rate.size() / 2];

  RealtimeFigures rt[2];
  if (!no_rt) {
    for (int i = 0; i < 2; ++i) rt[i] = FlyRealtime(client, rates[i], rt_seconds);
  }
  client.ShutdownNodes();
  nodes.Stop();

  std::printf("\nLockstep (QTW tilt 15, %llu steps x %d runs, median run by rate; message %zu B ping / %zu B pong)\n",
              static_cast<unsigned long long>(steps), reps, ping_bytes, pong_bytes);
  std::printf("| path | round trips/s | round trip p50 (us) | p99 (us) | mean (us) |\n|---|---|---|---|---|\n");
  std::printf("| rig lockstep (plant->scas->plant + step) | %.0f | %.1f | %.1f | %.1f |\n", rig_fig.steps_per_s,
              rig_fig.cycle.p50_us, rig_fig.cycle.p99_us, rig_fig.cycle.mean_us);
  std::printf("| bare Fast DDS ping-pong (same types, QoS, profile) | %.0f | %.1f | %.1f | %.1f |\n", dds.per_s,
              dds.rtt.p50_us, dds.rtt.p99_us, dds.rtt.mean_us);
  std::printf("| bare pipe ping-pong | %.0f | %.1f | %.1f | %.1f |\n", pipe.per_s, pipe.rtt.p50_us, pipe.rtt.p99_us,
              pipe.rtt.mean_us);
  std::printf("ratios (rig time per step / floor round trip): rig/DDS p50 %.2f, p99 %.2f, rate %.2f; "
              "rig/pipe p50 %.2f, p99 %.2f, rate %.2f\n",
              rig_fig.cycle.p50_us / dds.rtt.p50_us, rig_fig.cycle.p99_us / dds.rtt.p99_us, dds.per_s / rig_fig.steps_per_s,
              rig_fig.cycle.p50_us / pipe.rtt.p50_us, rig_fig.cycle.p99_us / pipe.rtt.p99_us, pipe.per_s / rig_fig.steps_per_s);
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& f = runs[i];
    std::printf("run %zu: %.0f steps/s in the loop, Fly wall %.3f s (%.0f steps/s incl. setup), plant->scas p50 %.1f us "
                "p99 %.1f us; CPU ms/1000 steps plant %.1f scas %.1f driver %.1f; ctx switches/step plant %.1f scas "
                "%.1f driver %.1f\n",
                i, f.steps_per_s, f.wall_s, static_cast<double>(steps) / f.wall_s, f.to_scas.p50_us, f.to_scas.p99_us,
                f.cpu_ms_per_kstep[0], f.cpu_ms_per_kstep[1], f.cpu_ms_per_kstep[2], f.ctx_per_step[0],
                f.ctx_per_step[1], f.ctx_per_step[2]);
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& p = runs[i].packets_per_step;
    std::printf("run %zu: packets/step (rx+tx, whole namespace) rig-plant %.2f off loopback, %.2f loopback; "
                "rig-scas %.2f off loopback, %.2f loopback; machine softirq CPU ms/1000 steps %.1f\n",
                i, p[0].first, p[0].second, p[1].first, p[1].second, runs[i].softirq_ms_per_kstep);
  }
  std::printf("bare DDS ping-pong: bench_rig_peer packets/round trip (rx+tx, whole namespace) %.2f off loopback, "
              "%.2f loopback\n",
              dds.peer_packets.first, dds.peer_packets.second);
  std::printf("lockstep runs bit-identical: %s; goal >= 10000 steps/s: %s\n", identical ? "yes" : "NO",
              rig_fig.steps_per_s >= 10000 ? "met" : "missed");
  if (!no_inprocess) {
    std::printf("\nIn-process transport (rig mode inprocess; same run, median of %zu, wall incl. setup)\n", inproc_rate.size());
    std::printf("| path | steps/s |\n|---|---|\n");
    std::printf("| in-process lockstep (the node loops on the in-process bus, no middleware) | %.0f |\n", inproc);
    std::printf("| DDS rig lockstep, in the loop (median run) | %.0f |\n", rig_fig.steps_per_s);
    std::printf("| DDS rig lockstep, Fly wall incl. setup (median run) | %.0f |\n", static_cast<double>(steps) / rig_fig.wall_s);
    std::printf("| bare pipe ping-pong (round trips/s, the multi-process floor) | %.0f |\n", pipe.per_s);
    std::printf("ratios: in-process / DDS lockstep %.1f (in the loop), %.1f (wall); in-process / pipe floor %.1f; "
                "in-process frames bit-identical to the DDS run: %s; goal >= 20x DDS lockstep: %s\n",
                inproc / rig_fig.steps_per_s, inproc * rig_fig.wall_s / static_cast<double>(steps), inproc / pipe.per_s,
                inproc_identical ? "yes" : "NO", inproc >= 20.0 * rig_fig.steps_per_s ? "met" : "missed");
  }
  if (!no_rt) {
    std::printf("\nReal time (%.1f s each; lateness = wake-up - absolute deadline)\n", rt_seconds);
    std::printf("| rate | bare clock_nanosleep (1 ns slack) p50 / p99 (us) | rig-plant p50 / p99 (us) | ratio p50 / p99 | "
                "plant late / overruns | sensor-frame write period deviation p50 / p99 (us) |\n|---|---|---|---|---|---|\n");
    for (int i = 0; i < 2; ++i) {
      std::printf("| %.0f Hz | %.1f / %.1f | %.1f / %.1f | %.2f / %.2f | %llu / %llu of %llu | %.1f / %.1f |%s\n", rates[i],
                  bare[i].p50_us, bare[i].p99_us, rt[i].plant.p50_us, rt[i].plant.p99_us,
                  rt[i].plant.p50_us / bare[i].p50_us, rt[i].plant.p99_us / bare[i].p99_us,
                  static_cast<unsigned long long>(rt[i].plant.late), static_cast<unsigned long long>(rt[i].plant.overruns),
                  static_cast<unsigned long long>(rt[i].plant.loops), rt[i].frame_period_dev.p50_us,
                  rt[i].frame_period_dev.p99_us, rt[i].complete ? "" : " (incomplete)");
    }
    for (int i = 0; i < 2; ++i) {
      std::printf("bare loop with the default timer slack at %.0f Hz: p50 %.1f us, p99 %.1f us\n", rates[i],
                  bare_default_slack[i].p50_us, bare_default_slack[i].p99_us);
    }
  }
  std::printf("loadavg at end %s\n", LoadAvg().c_str());
  if (!figures_path.empty()) {
    std::map<std::string, double> fig = {
        {"rig_steps_per_s", rig_fig.steps_per_s},
        {"rig_cycle_p50_us", rig_fig.cycle.p50_us},
        {"rig_cycle_p99_us", rig_fig.cycle.p99_us},
        {"rig_to_scas_p50_us", rig_fig.to_scas.p50_us},
        {"rig_plant_packets_per_step", rig_fig.packets_per_step[0].first},
        {"rig_plant_lo_packets_per_step", rig_fig.packets_per_step[0].second},
        {"rig_scas_packets_per_step", rig_fig.packets_per_step[1].first},
        {"rig_cpu_ms_per_kstep_plant", rig_fig.cpu_ms_per_kstep[0]},
        {"rig_cpu_ms_per_kstep_scas", rig_fig.cpu_ms_per_kstep[1]},
        {"rig_cpu_ms_per_kstep_driver", rig_fig.cpu_ms_per_kstep[2]},
        {"rig_softirq_ms_per_kstep", rig_fig.softirq_ms_per_kstep},
        {"rig_identical", identical ? 1.0 : 0.0},
        {"dds_per_s", dds.per_s},
        {"dds_p50_us", dds.rtt.p50_us},
        {"dds_p99_us", dds.rtt.p99_us},
        {"dds_peer_packets_per_rt", dds.peer_packets.first},
        {"dds_peer_lo_packets_per_rt", dds.peer_packets.second},
        {"pipe_per_s", pipe.per_s},
    };
    for (size_t i = 0; i < runs.size(); ++i) fig["rig_steps_per_s_run" + std::to_string(i)] = runs[i].steps_per_s;
    if (!no_inprocess) fig["inprocess_steps_per_s"] = inproc;
    if (!no_rt) {
      for (int i = 0; i < 2; ++i) {
        const std::string r = std::to_string(static_cast<int>(rates[i]));
        fig["rt" + r + "_plant_p50_us"] = rt[i].plant.p50_us;
        fig["rt" + r + "_plant_p99_us"] = rt[i].plant.p99_us;
        fig["rt" + r + "_plant_late"] = static_cast<double>(rt[i].plant.late);
        fig["rt" + r + "_plant_overruns"] = static_cast<double>(rt[i].plant.overruns);
        fig["rt" + r + "_plant_loops"] = static_cast<double>(rt[i].plant.loops);
        fig["rt" + r + "_complete"] = rt[i].complete ? 1.0 : 0.0;
        fig["rt" + r + "_frame_dev_p99_us"] = rt[i].frame_period_dev.p99_us;
        fig["rt" + r + "_bare_p50_us"] = bare[i].p50_us;
        fig["rt" + r + "_bare_p99_us"] = bare[i].p99_us;
      }
    }
    std::ofstream out(figures_path);
    for (const auto& [name, value] : fig) out << name << ' ' << value << '\n';
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", figures_path.c_str());
      return 1;
    }
  }
  return identical ? 0 : 1;
}
