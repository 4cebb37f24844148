#pragma once
// A local rig (rig-plant + rig-scas child processes on a per-test-process DDS domain) and a
// QTW test point, shared by the rig tests.

#include <gtest/gtest.h>

#include <sys/types.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/rig_client.h"
#include "rig/test_point.h"
#include "tests/dds/test_domain.h"

namespace clearrig::test {

/// QTW at tilt `tilt` with the baseline gains, pitch step 0.05 rad at 0.1 s, 1 kHz, lockstep.
inline rig::RunConfig QtwPoint(const std::string& point = "15", uint64_t steps = 2000) {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "baseline");
  const auto* pi = dynamic_cast<const clearance::models::PiRateScas*>(scas.get());
  if (pi == nullptr) throw std::runtime_error("qtw baseline is not a PI+rate law");
  rig::RunConfig c = rig::PointConfig(*model, *pi, model->OperatingPoint(point), point);
  c.mode = rig::StepMode::kLockstep;
  c.plant_rate_hz = 1000.0;
  c.frame_divider = 1;
  c.num_steps = steps;
  c.manoeuvre.kind = rig::ManoeuvreKind::kPitchStep;
  c.manoeuvre.amplitude_rad = 0.05;
  c.manoeuvre.start_s = 0.1;
  return c;
}

/// Context switches of `pid`'s main thread so far (/proc/<pid>/status), -1 when gone.
inline long ContextSwitches(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long total = 0;
  bool seen = false;
  while (f >> key) {
    if (key == "voluntary_ctxt_switches:" || key == "nonvoluntary_ctxt_switches:") {
      long v = 0;
      f >> v;
      total += v;
      seen = true;
    }
  }
  return seen ? total : -1;
}

/// Waits until `pid`'s main thread switches more than `per_100ms` times in a 100 ms window: a
/// node answering frames (lockstep ~1000, 500 Hz ~50 per 100 ms; idle ~5). Lets a test kill a
/// node mid-run whatever the set-up took under load. False on timeout.
inline bool WaitUntilBusy(pid_t pid, long per_100ms, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  long before = ContextSwitches(pid);
  while (before >= 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const long now = ContextSwitches(pid);
    if (now - before > per_100ms) return true;
    before = now;
  }
  return false;
}

/// One local rig per test binary, started on first use.
class RigEnv {
 public:
  static RigEnv& Get() {
    static RigEnv env;
    return env;
  }
  rig::RigClient& client() { return *client_; }
  /// The nodes' last statuses, one line each (for failure messages).
  std::string NodeDump() const {
    std::string out;
    for (const auto& [id, v] : client_->nodes()) {
      out += "  node " + std::to_string(id) + (v.status.kind == rig::NodeKind::kPlant ? " plant" : " scas") +
             " state " + rig::NodeStateName(v.status.state) + " run " + std::to_string(v.status.run_id) +
             " step " + std::to_string(v.status.step) + " loops " + std::to_string(v.status.loops) + " '" +
             rig::NameOf(v.status.message) + "'\n";
    }
    return out;
  }
  rig::LocalRig& local() { return *local_; }
  /// After a node crashed, restarts both and renews the driver's participant (as the campaign
  /// rig does: a surviving plant keeps the dead SCAS's shared-memory port mapped and its DDS
  /// matches; a surviving driver can stay deaf to the restarted nodes) and waits for both.
  void Heal() {
    if (!local_->plant().running() || !local_->scas().running()) {
      local_->Restart();
      client_->Reconnect();
    }
    // By pid: right after a restart the dead nodes' last statuses are still fresh.
    ASSERT_TRUE(client_->WaitForNodes(std::chrono::seconds(15), static_cast<uint32_t>(local_->plant().pid()),
                                      static_cast<uint32_t>(local_->scas().pid())));
  }

 private:
  RigEnv() {
    rig::LocalRigOptions o;
    o.plant_exe = CLEARRIG_RIG_PLANT;
    o.scas_exe = CLEARRIG_RIG_SCAS;
    o.dds.domain = TestDomain();
    local_ = std::make_unique<rig::LocalRig>(o);
    rig::RigClientOptions co;
    co.dds.domain = o.dds.domain;
    client_ = std::make_unique<rig::RigClient>(co);
    client_->WaitForNodes(std::chrono::seconds(15));
  }
  std::unique_ptr<rig::LocalRig> local_;
  std::unique_ptr<rig::RigClient> client_;
};

}  // namespace clearrig::test
