#pragma once
// A local rig whose trace history is small (8 blocks instead of 256), so that a slow or stopped
// driver fills it within a fraction of a run: the slow-party and SIGTERM tests exercise the
// plant's wait for room (lockstep) and its rig fault (real time) in every repetition. Same
// mechanism as the deployed profile, smaller bound.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "rig/child_process.h"
#include "rig/recording.h"
#include "rig/rig_client.h"
#include "tests/dds/test_domain.h"
#include "tests/rig/rig_fixture.h"

namespace clearrig::test {

/// Trace blocks the small-history profile keeps (writer and reader each).
constexpr int kSmallTraceHistory = 8;

/// Writes the project's profile with the clearrig/trace history cut to kSmallTraceHistory
/// blocks to a file of this process; returns its path.
inline std::string SmallTraceProfile() {
  static const std::string path = [] {
    std::ifstream in(std::string(CLEARRIG_SOURCE_DIR) + "/deploy/dds/profiles.xml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    const std::string from = "<max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256";
    const std::string to = "<max_samples>" + std::to_string(kSmallTraceHistory) +
                           "</max_samples><max_instances>1</max_instances><max_samples_per_instance>" +
                           std::to_string(kSmallTraceHistory);
    int replaced = 0;
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
      s.replace(at, from.size(), to);
      ++replaced;
    }
    if (replaced != 2) throw std::runtime_error("profile: expected the trace writer and reader history (256)");
    const std::string p = "/tmp/clearrig-small-trace-" + std::to_string(::getpid()) + ".xml";
    std::ofstream(p) << s;
    return p;
  }();
  return path;
}

/// rig-plant + rig-scas on a domain of their own with the small-history profile, and a driver.
class SlowRig {
 public:
  explicit SlowRig(std::chrono::microseconds trace_take_delay = std::chrono::microseconds(0)) {
    // ctest sets FASTRTPS_DEFAULT_PROFILES_FILE to the project profile; Fast DDS keeps the first
    // definition of a profile name, so its 256-block trace QoS would win over the file given
    // here (in this process and in the nodes, which inherit the environment).
    ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    domain_ = ExtraTestDomain();
    rig::LocalRigOptions o;
    o.plant_exe = CLEARRIG_RIG_PLANT;
    o.scas_exe = CLEARRIG_RIG_SCAS;
    o.dds.domain = domain_;
    o.dds.profile_path = SmallTraceProfile();
    local_ = std::make_unique<rig::LocalRig>(o);
    client_options_.dds = o.dds;
    client_options_.trace_take_delay = trace_take_delay;
    client_ = std::make_unique<rig::RigClient>(client_options_);
    Heal();
  }
  /// Removes this process's driver participant, for a test whose driver is another process:
  /// every trace reader on the domain must take the blocks (keep-all), and an idle second
  /// driver would hold the plant until its 10 s wait ends (docs/icd.md: one driver per rig).
  void DropDriver() { client_.reset(); }
  rig::RigClient& client() { return *client_; }
  rig::LocalRig& local() { return *local_; }
  int domain() const { return domain_; }
  /// Restarts both nodes (as the campaign rig does after a rig fault) and waits for them.
  void Restart() {
    local_->Restart();
    if (client_) {
      client_->Reconnect();
    } else {
      client_ = std::make_unique<rig::RigClient>(client_options_);
    }
    Heal();
  }
  void Heal() {
    ASSERT_TRUE(client_->WaitForNodes(std::chrono::seconds(15), static_cast<uint32_t>(local_->plant().pid()),
                                      static_cast<uint32_t>(local_->scas().pid())));
  }

 private:
  int domain_ = 0;
  std::unique_ptr<rig::LocalRig> local_;
  rig::RigClientOptions client_options_;
  std::unique_ptr<rig::RigClient> client_;
};

/// Outcomes of repeated disturbed runs: each is the quiet one or a rig fault.
struct Tally {
  int exact = 0;   ///< completed, equal to the offline (quiet) run
  int faults = 0;  ///< rig faults
  std::string Summary() const {
    return std::to_string(exact) + " exact, " + std::to_string(faults) + " rig faults";
  }
};

/// The quiet outcome of a lockstep run is the offline simulation of its configuration (the
/// rig equals it to 1e-9, RigLockstep tests): a completed run must be that run, every frame, and
/// so give its verdict. Anything else must be a rig fault. Adds the run to `t`.
inline void ExpectQuietOrFault(const rig::Recording& rec, Tally& t, const std::string& what) {
  if (rec.outcome == rig::RunOutcome::kRigFault) {
    ++t.faults;
    std::printf("  %s: rig fault: %s\n", what.c_str(), rec.message.c_str());
    // An unanswered frame names what the SCAS last said (its state in which run), or "none heard".
    if (rec.message.find("no actuator frame") != std::string::npos) {
      EXPECT_NE(rec.message.find("(SCAS status: "), std::string::npos) << what << ": " << rec.message;
    }
    return;
  }
  const rig::Recording off = rig::SimulateOffline(rec.config);
  EXPECT_EQ(rec.outcome, off.outcome) << what << ": " << rec.message;
  ASSERT_EQ(rec.sensors.size(), off.sensors.size()) << what << ": a run judged on an incomplete trace";
  ASSERT_EQ(rec.actuators.size(), off.actuators.size()) << what;
  EXPECT_LE(rig::MaxTraceDifference(rec, off), 1e-9) << what << ": another run than the quiet one";
  EXPECT_EQ(rig::TraceGaps(rec, rec.config.num_steps), "") << what;
  ++t.exact;
}

}  // namespace clearrig::test
