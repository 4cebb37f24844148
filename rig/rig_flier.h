#pragma once
// The rig behind the runner's `hil` stages: RigFlier (flies one uncertain point through a
// RunPort -- rig-plant + rig-scas over DDS, or the in-process rig -- and judges each run's
// criteria on the recorded traces through the core's hil plan), DdsRunPort, and CampaignRig (a
// local rig started for the campaign, an attached one, or the in-process rig).

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/campaign/rig_section.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/runner/hil.h"
#include "clearance/util/yaml_view.h"
#include "rig/domain_lease.h"
#include "rig/rig_client.h"
#include "rig/run_port.h"

namespace clearrig::rig {

/// The campaign's `rig:` section, parsed and validated with the campaign
/// (clearance/campaign/rig_section.h); the flier maps it onto RunConfig.
using RigSettings = clearance::RigSection;

/// The rig's fault kind of a campaign fault kind (equal values, checked at compile time).
FaultKind ToFaultKind(clearance::RigFaultKind k);
/// The rig's step mode of the campaign's.
StepMode ToStepMode(clearance::RigStepMode m);

/// Flies campaign points on a rig through a RunPort (rig/run_port.h): the point's plant and gains (PointConfig), each manoeuvre of
/// the stage's plan (pitch steps, doublets, sweeps; clearance::HilPlan), the campaign's
/// sensors/actuators/faults. Each trace is judged on the true attitude (C x + D u of the plant)
/// by the core (clearance::JudgeFlownRun); the stored trace is every run's, downsampled, one
/// after the other. Not thread-safe (one point at a time, as PointFlier).
class RigFlier final : public clearance::PointFlier {
 public:
  /// Throws clearance::InputError when the law is not a PI+rate law, a channel named in the
  /// settings does not exist, or the test point cannot be flown (IDL bounds).
  RigFlier(const clearance::CampaignSpec& spec, RigSettings settings, RunPort& port);

  clearance::HilRunRecord Fly(const Eigen::VectorXd& u, const clearance::HilPlan& plan) override;
  /// RunPort::WaitUp: the rig's nodes are up.
  bool WaitUp(std::chrono::milliseconds wait) override { return port_.WaitUp(wait); }
  /// Fly(u, plan) with the plan of a stage without `manoeuvres` (pitch steps, DefaultHilPlan).
  clearance::HilRunRecord Fly(const Eigen::VectorXd& u) { return Fly(u, default_plan_); }

  /// The run configuration of uncertain point u for a step of `amplitude_rad` flown for
  /// `duration_s` after the start. Throws std::invalid_argument.
  RunConfig ConfigFor(const Eigen::VectorXd& u, double amplitude_rad, double duration_s) const;
  /// The run configuration of uncertain point u flying manoeuvre `m` from start_s on: a pitch
  /// step for the rig's duration_s (when > 0) or m.record_s(), a doublet or sweep for
  /// m.record_s(). Throws std::invalid_argument.
  RunConfig ConfigFor(const Eigen::VectorXd& u, const clearance::ManoeuvreSpec& m) const;
  /// The trace the criteria judge, from a recording flown with ConfigFor: times from the
  /// manoeuvre onset, command = pilot command, response = true attitude.
  static clearance::ResponseTrace JudgedTrace(const Recording& rec, double start_s);

 private:
  const clearance::CampaignSpec& spec_;
  RigSettings settings_;
  RunPort& port_;
  const clearance::models::PiRateScas* law_ = nullptr;
  clearance::HilPlan default_plan_;
};

/// The RunPort of a rig on Fast DDS: runs flown by a RigClient; after a rig fault the driver's
/// participant is renewed and the local nodes (when there are) restarted. Not copyable.
class DdsRunPort final : public RunPort {
 public:
  /// Flies on `client`'s rig; `node_timeout` bounds the wait for the nodes after a heal.
  DdsRunPort(RigClient& client, std::chrono::milliseconds node_timeout) : client_(client), node_timeout_(node_timeout) {}
  /// The local nodes to restart after a rig fault (null: attached rig, nothing restarted).
  void set_local(LocalRig* local) { local_ = local; }

  /// RigClient::Fly.
  Recording Fly(RunConfig config) override { return client_.Fly(std::move(config)); }
  /// Restarts the local nodes (if any), renews the driver's participant, waits for the nodes.
  void Heal() override;
  /// The nodes are up (fresh READY status of both; a local rig's own processes). A rig that is
  /// not is healed again once per node timeout (local: restarted; attached: participant renewed).
  bool WaitUp(std::chrono::milliseconds wait) override;
  /// RigClient::stopped.
  bool stopped() const override { return client_.stopped(); }
  /// The last status of every node that reported run `run_id`.
  std::vector<StatusSample> NodeStatuses(uint64_t run_id) const override;

 private:
  RigClient& client_;
  std::chrono::milliseconds node_timeout_;
  LocalRig* local_ = nullptr;
  std::chrono::steady_clock::time_point last_heal_ = std::chrono::steady_clock::now();
};

/// Where the rig nodes and the profile come from.
struct RigStartOptions {
  std::string profile_path;  ///< DDS profile file ("" = the project's loopback profile)
  int domain = -1;           ///< overrides RigSettings::domain when >= 0
  std::string plant_exe;     ///< "" = DefaultNodeExe("rig-plant")
  std::string scas_exe;      ///< "" = DefaultNodeExe("rig-scas")
  const std::atomic<bool>* stop = nullptr;  ///< SIGTERM: rig waits and runs return at once
  std::string security_dir;  ///< DDS-Security directory of this rig ("" = $CLEARRIG_SECURITY_DIR, if set)
  /// One of several stations: nodes that do not come up are no error (the station is down and
  /// the stage waits for it, PointFlier::WaitUp); otherwise the constructor throws.
  bool may_start_down = false;
};

/// The rig of one campaign: local nodes (stopped on destruction), an attached rig (both with the
/// driver participant) or the in-process rig (mode inprocess: no DDS, no nodes), and the flier.
/// Not copyable.
class CampaignRig {
 public:
  /// Starts (or attaches to) the rig and waits for both nodes. Throws std::runtime_error when
  /// the nodes cannot be started or do not appear within node_timeout_s (or a stop came first);
  /// InputError as RigFlier.
  CampaignRig(const clearance::CampaignSpec& spec, RigSettings settings, const RigStartOptions& options);
  ~CampaignRig();
  CampaignRig(const CampaignRig&) = delete;
  CampaignRig& operator=(const CampaignRig&) = delete;

  RigFlier& flier() { return *flier_; }    ///< the flier
  int domain() const { return domain_; }   ///< DDS domain in use (-1: in-process rig)
  LocalRig* local() { return local_.get(); }  ///< the local nodes (null when attached)

 private:
  int domain_ = 0;
  DomainLease lease_;  // held while a local rig uses a domain it chose
  std::unique_ptr<LocalRig> local_;
  std::unique_ptr<RigClient> client_;
  std::unique_ptr<RunPort> port_;  // DdsRunPort on client_, or InProcessRunPort
  std::unique_ptr<RigFlier> flier_;
};

}  // namespace clearrig::rig
