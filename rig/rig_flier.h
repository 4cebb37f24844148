#pragma once
// The rig behind the runner's `hil` stages: the campaign's `rig:` section, RigFlier (flies one
// uncertain point on rig-plant + rig-scas over DDS and judges each run's criteria on the
// recorded traces through the core's hil plan) and CampaignRig (a local rig started for the
// campaign, or an attached one).

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/runner/hil.h"
#include "clearance/util/yaml_view.h"
#include "rig/domain_lease.h"
#include "rig/rig_client.h"

namespace clearrig::rig {

/// One fault of the campaign's `rig.faults` list (times in seconds from run start).
struct FaultSetting {
  FaultKind kind = FaultKind::kNone;
  std::string channel;      ///< plant output (sensor faults) or input (actuator faults); "" otherwise
  double start_s = 0.0;     ///< onset (s)
  double end_s = 0.0;       ///< end (s); 0 = never ends
  double value = 0.0;       ///< bias (channel unit) | loss factor | delay (plant steps)
  std::optional<clearance::YamlView> channel_node;  ///< for located errors
};

/// The campaign's `rig:` section (docs/campaign.md). Plain struct.
struct RigSettings {
  bool attach = false;              ///< attach to a rig on the domain instead of starting one
  int domain = -1;                  ///< DDS domain; -1: local rig a free leased id (DomainLease), attach 0
  StepMode step = StepMode::kLockstep;
  double plant_rate_hz = 1000.0;    ///< plant integration rate (Hz)
  int frame_divider = 1;            ///< sensor frame (SCAS rate) every N plant steps
  double start_s = 0.5;             ///< manoeuvre start (s from run start)
  double duration_s = 0.0;          ///< flown after the start; 0 = longest criterion duration
  std::uint64_t noise_seed = 1;     ///< sensor noise seed
  std::map<std::string, SensorModel> sensors;      ///< by plant output name
  std::map<std::string, ActuatorModel> actuators;  ///< by plant input name
  std::vector<FaultSetting> faults;
  int trace_samples = 400;          ///< stored trace length (downsampled)
  double node_timeout_s = 15.0;     ///< wait for both nodes READY
  double progress_timeout_s = 5.0;  ///< longest time without frames
  bool realtime_priority = false;   ///< local nodes try SCHED_FIFO + mlockall
  std::optional<clearance::YamlView> node;  ///< the section (for located errors)
};

/// Parses the `rig:` section (an absent section gives the defaults). Throws
/// clearance::InputError naming file:line:column and the field.
RigSettings ParseRigSettings(const clearance::YamlView& rig);

/// Short names of the fault kinds: sensor_freeze, sensor_dropout, sensor_bias_step,
/// actuator_stuck, actuator_loss, frame_drop, frame_delay.
const char* FaultKindName(FaultKind k);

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
