#pragma once
// The rig behind the runner's `hil` stages: RigFlier (flies one
// uncertain point on rig-plant + rig-scas over DDS and judges each run's criteria on the
// recorded traces through the core's hil plan) and CampaignRig (a local rig started for the
// campaign, or an attached one).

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

namespace clearrig::rig {

/// The campaign's `rig:` section, parsed and validated with the campaign
/// (clearance/campaign/rig_section.h); the flier maps it onto RunConfig.
using RigSettings = clearance::RigSection;

/// The rig's fault kind of a campaign fault kind (equal values, checked at compile time).
FaultKind ToFaultKind(clearance::RigFaultKind k);
/// The rig's step mode of the campaign's.
StepMode ToStepMode(clearance::RigStepMode m);

/// Flies campaign points on a rig: the point's plant and gains (PointConfig), each manoeuvre of
/// the stage's plan (pitch steps, doublets, sweeps; clearance::HilPlan), the campaign's
/// sensors/actuators/faults. Each trace is judged on the true attitude (C x + D u of the plant)
/// by the core (clearance::JudgeFlownRun); the stored trace is every run's, downsampled, one
/// after the other. Not thread-safe (one point at a time, as PointFlier).
class RigFlier final : public clearance::PointFlier {
 public:
  /// Throws clearance::InputError when the law is not a PI+rate law, a channel named in the
  /// settings does not exist, or the test point cannot be flown (IDL bounds).
  RigFlier(const clearance::CampaignSpec& spec, RigSettings settings, RigClient& client, LocalRig* local);

  clearance::HilRunRecord Fly(const Eigen::VectorXd& u, const clearance::HilPlan& plan) override;
  /// Fly(u, plan) with the plan of a stage without `manoeuvres` (pitch steps, DefaultHilPlan).
  clearance::HilRunRecord Fly(const Eigen::VectorXd& u) { return Fly(u, default_plan_); }
  /// The local nodes to restart after a rig fault (null: attached rig, nothing restarted).
  void set_local(LocalRig* local) { local_ = local; }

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
  void Heal();

  const clearance::CampaignSpec& spec_;
  RigSettings settings_;
  RigClient& client_;
  LocalRig* local_;
  const clearance::models::PiRateScas* law_ = nullptr;
  clearance::HilPlan default_plan_;
};

/// Where the rig nodes and the profile come from.
struct RigStartOptions {
  std::string profile_path;  ///< DDS profile file ("" = the project's loopback profile)
  int domain = -1;           ///< overrides RigSettings::domain when >= 0
  std::string plant_exe;     ///< "" = DefaultNodeExe("rig-plant")
  std::string scas_exe;      ///< "" = DefaultNodeExe("rig-scas")
  const std::atomic<bool>* stop = nullptr;  ///< SIGTERM: rig waits and runs return at once
};

/// The rig of one campaign: local nodes (stopped on destruction) or an attached rig, the driver
/// participant and the flier. Not copyable.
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
  int domain() const { return domain_; }   ///< DDS domain in use
  LocalRig* local() { return local_.get(); }  ///< the local nodes (null when attached)

 private:
  int domain_ = 0;
  DomainLease lease_;  // held while a local rig uses a domain it chose
  std::unique_ptr<LocalRig> local_;
  std::unique_ptr<RigClient> client_;
  std::unique_ptr<RigFlier> flier_;
};

}  // namespace clearrig::rig
