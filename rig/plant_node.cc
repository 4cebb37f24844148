#include "rig/plant_node.h"

#include <unistd.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

namespace clearrig::rig {
namespace {

/// Real time: the requested actuator deadline in frame periods. At exactly one period every
/// answer that comes a microsecond late is a miss (measured: 351 misses in a healthy 350-frame
/// run at 500 Hz); two periods leave a period of jitter.
constexpr int64_t kDeadlinePeriods = 2;
/// Real time: a SCAS silent for kSilentDeadlines consecutive missed deadlines, and at least
/// kSilentMinS, is a rig fault: 100 ms at 500 Hz and 1 kHz, 200 ms at 100 Hz; well inside the
/// 0.5 s liveliness lease, and not tripped by a 40 ms preemption on a loaded 2-core machine
/// (seen with a bound of 40 ms while a build ran).
constexpr int kSilentDeadlines = 10;
/// Real time: a wake-up later than this ends the run as a rig fault (kFaultLoopStall): the
/// steps that follow a stall run back to back to catch up, so the SCAS no longer sees a
/// real-time plant (a SIGSTOPped plant gave other verdicts). The SCAS silence bound's value.
constexpr int64_t kStallFaultNs = 100000000;
/// Lockstep: longest wait for room in the trace history (the driver acknowledges nothing):
/// longer than the driver's own progress timeout (5 s), so a slow driver decides first.
constexpr double kTraceWaitS = 10.0;
constexpr double kSilentMinS = 0.1;

}  // namespace

PlantNode::PlantNode(const NodeSettings& settings, PlantPort& port, const std::atomic<bool>& stop)
    : opt_(settings), bus_(port), stop_(stop) {
  status_.node_id = static_cast<uint32_t>(::getpid());
  status_.kind = NodeKind::kPlant;
  CopyName(opt_.name, status_.name);
}

int PlantNode::Run() {
  last_activity_ = Clock::now();
  PublishStatus("started");
  return RunNodeLoop(*this, opt_, stop_, [this] { bus_.WaitCommands(std::chrono::milliseconds(20)); });
}

bool PlantNode::Poll() {
  if (discovery_.RenewIfUnheard(bus_, opt_.name, NameOf(status_.message), status_.run_id)) PublishStatus(nullptr);  // between runs: Fly() returns only at a run's end
  RunConfig c;
  try {
    while (bus_.Take(c)) {
      last_activity_ = Clock::now();
      plant_.Configure(c);
      status_.run_id = c.run_id;
      // READY only once the frame topics are matched both ways (bounded wait): frames
      // written before a volatile reader matched would be lost.
      bus_.WaitMatched(opt_.step_timeout, &stop_);
      life_.Configure(c.run_id);
      Announce("configured");
    }
  } catch (const std::exception& e) {
    life_.Refuse(kFaultBadConfig);
    Announce(e.what());
  }
  ControlMsg m;
  while (bus_.Take(m)) {
    last_activity_ = Clock::now();
    Handle(m);
  }
  MaybeStatus();
  return !shutdown_;
}

void PlantNode::Exit() {
  life_.Exit();
  Announce("exiting");
  // Reliable, but a node that leaves at once takes its retransmissions with it: the driver (or a
  // third-party one) would miss the "exiting" a lost datagram carried (ICD M8: gone within 1 s).
  bus_.FlushStatus(std::chrono::milliseconds(500));
}

void PlantNode::Handle(const ControlMsg& m) {
  switch (life_.OnControl(m)) {  // the shared lifecycle (rig/node_lifecycle.h)
    case NodeLifecycle::Action::kShutdown: shutdown_ = true; break;
    case NodeLifecycle::Action::kReset: Announce("reset"); break;
    case NodeLifecycle::Action::kStopRun: Announce("ready"); break;
    case NodeLifecycle::Action::kStart: Fly(); break;
    case NodeLifecycle::Action::kNone: break;
  }
}

void PlantNode::Fly() {
  plant_.Configure(RunConfig(plant_.config()));  // fresh state for every START (setup: may allocate)
  status_.run_id = plant_.config().run_id;
  stats_.Reset();
  life_.Start();
  Announce("running");
  // Frames written before discovery matched SCAS and driver would be lost (volatile).
  bus_.WaitMatched(opt_.step_timeout, &stop_);
  const bool lockstep = plant_.config().mode == StepMode::kLockstep;
  uint32_t code = kFaultNone;
  std::string msg = "done";
  const int64_t period_ns = static_cast<int64_t>(1e9 / plant_.config().plant_rate_hz);
  // Real time: the default 50 us timer slack of a SCHED_OTHER thread would be most of the
  // wake-up lateness (bench_rig); ask for 1 ns on this thread for the run, restore after.
  const int slack_before = lockstep ? -1 : prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  if (slack_before >= 0) prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
  const uint64_t run = plant_.config().run_id;
  last_pilot_ = PilotSample{};
  bus_.BeginTrace(run);
  uint64_t last_frame_step = 0, last_answer_step = 0;  // real time: the tail of the trace
  // Real time: request the actuator deadline at kDeadlinePeriods frame periods + 1 ms (the SCAS offers
  // one period since its configuration); kSilentDeadlines consecutive misses while frames go
  // out make a silent SCAS a rig fault. Counted from the last answer (or injected frame drop).
  const uint64_t divider = static_cast<uint64_t>(plant_.config().frame_divider);
  if (!lockstep) {
    const bool set = bus_.SetActuatorDeadline(std::chrono::nanoseconds(RequestedDeadlineNs()));
    // The SCAS's offer (sent before its READY) may still be in flight: then the monitor is
    // incompatible until it lands. Without a monitor the liveliness lease (0.5 s) still
    // catches a silent SCAS.
    if (!set || !bus_.WaitDeadlineMonitor(std::chrono::milliseconds(500))) {
      std::fprintf(stderr, "rig-plant: run %llu: actuator deadline monitor not matched (%s)\n",
                   static_cast<unsigned long long>(plant_.config().run_id), bus_.ActuatorLinkSummary().c_str());
    }
  }
  timespec next{};  // the real-time clock starts once the run's endpoints are set up
  clock_gettime(CLOCK_MONOTONIC, &next);
  const int misses_at_start = bus_.ActuatorDeadlineMisses();
  status_.deadline_misses = 0;
  int misses_base = misses_at_start;
  const int silent_deadlines = SilentDeadlines();
  uint64_t answers = 0, foreign_answers = 0;  // real time: for the fault message
  bool was_stalled = false;
  const auto log_fault = [&](const std::string& what) {  // node log: what the plant saw of the SCAS
    std::fprintf(stderr, "rig-plant: run %llu step %llu: %s (%llu answers, %llu of other runs; %s)\n",
                 static_cast<unsigned long long>(run), static_cast<unsigned long long>(plant_.step()), what.c_str(),
                 static_cast<unsigned long long>(answers), static_cast<unsigned long long>(foreign_answers),
                 bus_.ActuatorLinkSummary().c_str());
  };
  while (!plant_.done()) {
    if (stop_) {  // SIGTERM: every step, so a node stops within a period whatever the rate
      code = kFaultAborted;
      msg = "aborted";
      break;
    }
    if (!lockstep) {  // absolute-deadline loop
      next.tv_nsec += period_ns;
      while (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; ++next.tv_sec; }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const int64_t late_ns = (now.tv_sec - next.tv_sec) * 1000000000LL + (now.tv_nsec - next.tv_nsec);
      stats_.Record(late_ns, period_ns);
      const bool stalled = late_ns > 100000000LL;
      if (stalled && !was_stalled) {  // rare: say so in the node log (a blocked DDS write, a frozen host)
        std::fprintf(stderr, "rig-plant: run %llu step %llu: frame loop %lld ms late\n",
                     static_cast<unsigned long long>(run), static_cast<unsigned long long>(plant_.step()),
                     static_cast<long long>(late_ns / 1000000));
      }
      was_stalled = stalled;  // the catch-up steps after a stall are late too: report once
      if (late_ns > kStallFaultNs) {  // the run no longer flew in real time: no verdict from it
        code = kFaultLoopStall;
        msg = "rig fault: real-time loop stalled " + std::to_string(late_ns / 1000000) + " ms at step " +
              std::to_string(plant_.step());
        log_fault(msg);
        break;
      }
    }
    bool changed = false;
    PilotSample pilot = plant_.Pilot(changed);
    if (changed) {
      pilot.timestamp_ns = MonotonicNs();
      if (bus_.Publish(pilot)) bus_.Trace(pilot);
      last_pilot_ = pilot;
      if (!DeliverTrace(lockstep, code, msg)) break;
    }
    SensorSample s;
    plant_.Measure(s);
    bus_.TraceSteps(s.step + 1);
    const bool frame = plant_.PublishesFrame();
    if (frame) {
      s.timestamp_ns = MonotonicNs();
      if (bus_.Publish(s)) bus_.Trace(s);
      if (!DeliverTrace(lockstep, code, msg)) break;
      last_frame_step = s.step;
    }
    if (frame && lockstep) {
      ActuatorSample a;
      bool interrupted = false;
      if (!AwaitAnswer(run, s.step, a, interrupted)) {
        code = interrupted ? kFaultAborted : kFaultScasSilent;
        msg = interrupted ? "aborted" : "rig fault: no actuator frame for step " + std::to_string(s.step);
        break;
      }
      bus_.Trace(a);
      if (!DeliverTrace(lockstep, code, msg)) break;
      plant_.Command(a.u_cmd);
    } else if (!lockstep) {
      ActuatorSample a;
      const int misses = bus_.ActuatorDeadlineMisses();
      bool delivered = true;
      while (delivered && bus_.Take(a)) {
        if (a.run_id == run) {
          bus_.Trace(a);
          delivered = DeliverTrace(lockstep, code, msg);
          plant_.Command(a.u_cmd);
          last_answer_step = a.step;
          misses_base = misses;
          ++answers;
        } else {
          ++foreign_answers;
        }
      }
      if (!delivered) break;
      if (!frame && plant_.step() % divider == 0) misses_base = misses;  // injected frame drop
      status_.deadline_misses = static_cast<uint64_t>(misses - misses_at_start);
      if (misses - misses_base >= silent_deadlines) {
        code = kFaultScasSilent;
        msg = "rig fault: SCAS silent for " + std::to_string(silent_deadlines) + " frame deadlines";
        log_fault(msg);
        break;
      }
      if (bus_.AliveActuatorWriters() == 0 && plant_.step() > 0) {
        code = kFaultScasSilent;
        msg = "rig fault: SCAS liveliness lost";
        log_fault(msg);
        break;
      }
    }
    if (!plant_.Advance()) {
      code = kFaultDiverged;
      msg = "plant diverged at step " + std::to_string(plant_.step());
      break;
    }
    status_.step = plant_.step();
    if (Interrupted(run)) {
      code = kFaultAborted;
      msg = "aborted";
      break;
    }
    MaybeStatus();
  }
  if (slack_before >= 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(slack_before), 0, 0, 0);
  if (!lockstep && code == kFaultNone) {
    // Real time: the answer to the last frame comes after the last step; record it too
    // (bounded wait of 100 ms), so that the trace holds an answer to every frame of the run.
    const auto end = Clock::now() + std::chrono::milliseconds(100);
    bool delivered = true;
    while (delivered && last_answer_step < last_frame_step && Clock::now() < end && !stop_) {
      bus_.WaitActuators(std::chrono::milliseconds(2));
      ActuatorSample a;
      while (delivered && bus_.Take(a)) {
        if (a.run_id == run) {
          bus_.Trace(a);
          delivered = DeliverTrace(true, code, msg);  // the run is over: waiting costs no deadline
          last_answer_step = a.step;
        }
      }
    }
  }
  if (!lockstep) status_.deadline_misses = static_cast<uint64_t>(bus_.ActuatorDeadlineMisses() - misses_at_start);
  // The last block before the final status: the driver takes the end of the run from status
  // and judges it only once every block up to this one arrived. Waiting for room costs no
  // deadline now (the run is over), in real time too.
  if (code != kFaultTraceLost) {
    bus_.EndTrace();
    DeliverTrace(true, code, msg);
  }
  status_.step = plant_.step();
  // A finished, diverged or aborted run returns to ready; a rig fault is reported as fault
  // (the driver's ABORT returns the node to ready).
  const bool rig_fault = code == kFaultScasSilent || code == kFaultTraceLost || code == kFaultLoopStall;
  life_.End(rig_fault, code);
  Announce(msg);
  // Only then remove the deadline monitor: deleting a reader waits for the participant's
  // event thread, which can be stuck for ~1 s sending to a SCAS that was killed while holding
  // its shared-memory port lock (seen in CI: the verdict came 1 s late). Commands that arrive
  // meanwhile wait in the control queue.
  if (!lockstep) bus_.SetActuatorDeadline(std::chrono::nanoseconds(0));
}

// After a Trace(): true when the block (if one was written) was accepted. A block that found
// the keep-all history full: lockstep waits for the driver to acknowledge earlier blocks
// (bounded by kTraceWaitS, SIGTERM and the driver's presence); real time does not wait (a
// deadline would be lost) and ends the run as a rig fault. On failure sets code/msg (a code
// set earlier is kept).
bool PlantNode::DeliverTrace(bool wait, uint32_t& code, std::string& msg) {
  if (!bus_.trace_pending()) return true;
  const auto end = Clock::now() + std::chrono::duration<double>(kTraceWaitS);
  while (wait && !stop_ && Clock::now() < end && bus_.TraceReaders() > 0) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (bus_.RetryTrace()) return true;
    MaybeStatus();
  }
  if (code == kFaultNone || code == kFaultDiverged) {
    code = kFaultTraceLost;
    msg = "rig fault: trace block " + std::to_string(bus_.trace_seq()) + " not delivered (" +
          (bus_.TraceReaders() == 0 ? std::string("no driver") : stop_ ? std::string("stopping")
           : wait ? "driver silent for " + std::to_string(static_cast<int>(kTraceWaitS)) + " s"
                  : std::string("driver behind: trace history full in real time")) + ")";
    std::fprintf(stderr, "rig-plant: run %llu: %s\n", static_cast<unsigned long long>(plant_.config().run_id), msg.c_str());
  }
  return false;
}

// Lockstep: waits for the actuator frame answering `step`. False on timeout / SCAS lost.
bool PlantNode::AwaitAnswer(uint64_t run, uint64_t step, ActuatorSample& answer, bool& interrupted) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + opt_.step_timeout;
  auto repeated = t0;
  for (;;) {
    ActuatorSample a;
    while (bus_.Take(a)) {
      if (a.run_id == run && a.step == step) {
        answer = a;
        return true;
      }
    }
    if (Clock::now() > deadline || stop_) return false;
    bus_.WaitActuators(std::chrono::milliseconds(50));
    if (Clock::now() - t0 > std::chrono::milliseconds(50)) {
      // A long wait (a slow SCAS or a lab link, not the ~0.1 ms of a normal step): the driver's
      // ABORT ends it at once, and the status goes on, so that the driver's next run does not
      // find this plant silent (or still in this run) for up to the step timeout.
      if (Interrupted(run, true)) {
        interrupted = true;
        return false;
      }
      MaybeStatus();
      // ICD A2: the pilot command the frame names, written again every 100 ms (an identical
      // copy, not traced twice). The matched wait at START counts the readers of a SCAS killed
      // a moment before (matched until its lease ends), so the run's first command could go out
      // before the new SCAS's pilot reader was matched: it waited for it and faulted "pilot
      // command missing" (interop_conformance on a loaded host, 2026-12-25).
      if (Clock::now() - repeated > std::chrono::milliseconds(100) && last_pilot_.run_id == run) {
        bus_.Publish(last_pilot_);
        repeated = Clock::now();
      }
    }
    if (Clock::now() - t0 > std::chrono::milliseconds(600) && bus_.AliveActuatorWriters() == 0) {
      return false;  // liveliness lost (lease 0.5 s): no need to wait the whole timeout
    }
  }
}

bool PlantNode::Interrupted(uint64_t run, bool every_step) {
  // Cheap: commands every 256 steps (SIGTERM is checked every step, at the loop's top).
  if (!every_step && (plant_.step() & 0xff) != 0) return false;
  ControlMsg m;
  while (bus_.Take(m)) {
    if (m.command == RunCommand::kShutdown) shutdown_ = true;
    if (m.command == RunCommand::kShutdown || ((m.command == RunCommand::kAbort || m.command == RunCommand::kStop) &&
                                               (m.run_id == 0 || m.run_id == run))) {
      return true;
    }
  }
  return stop_;
}

// Publishes the lifecycle's state and fault code with `msg`.
void PlantNode::Announce(const std::string& msg) {
  status_.state = life_.state();
  status_.fault_code = life_.fault_code();
  CopyName(msg, status_.message);
  PublishStatus(nullptr);
}
void PlantNode::MaybeStatus() {
  if (Clock::now() - last_status_ >= opt_.status_period) PublishStatus(nullptr);
}
void PlantNode::PublishStatus(const char* msg) {
  if (msg != nullptr) CopyName(msg, status_.message);
  status_.timestamp_ns = MonotonicNs();
  status_.loops = stats_.loops();
  status_.late_loops = stats_.late();
  status_.overruns = stats_.overruns();
  status_.lateness_hist = stats_.histogram();
  if (status_.state != NodeState::kRunning) {  // percentiles sort: not inside the loop
    status_.jitter_p50_ns = stats_.Quantile(0.5);
    status_.jitter_p99_ns = stats_.Quantile(0.99);
  }
  bus_.Publish(status_);
  last_status_ = Clock::now();
}

/// The requested deadline (ns): kDeadlinePeriods frame periods + 1 ms, because Fast DDS 2.9
/// truncates its deadline timer to whole milliseconds after each sample (a 4 ms deadline fired
/// 3 ms after the last answer: 37 misses in a healthy 350-frame run at 500 Hz in one CI run).
int64_t PlantNode::RequestedDeadlineNs() const { return kDeadlinePeriods * plant_.config().frame_period_ns() + 1000000; }

/// The silence bound of the configured run, in missed deadlines.
int PlantNode::SilentDeadlines() const {
  // A miss fires at least kDeadlinePeriods frame periods after the last answer.
  const double deadline_s = static_cast<double>(kDeadlinePeriods * plant_.config().frame_period_ns()) * 1e-9;
  return std::max(kSilentDeadlines, static_cast<int>(std::ceil(kSilentMinS / deadline_s)));
}

}  // namespace clearrig::rig
