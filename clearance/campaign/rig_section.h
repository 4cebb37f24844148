#pragma once
// The campaign's `rig:` section (docs/hil.md, "The rig: section"): the rig every hil stage
// flies on, parsed and validated with the rest of the campaign. Plain data; the rig (rig/)
// maps it onto its run configuration. Channel names are checked against the plant by the rig
// flier (they need the linearised plant), everything else here.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clearance/util/yaml_view.h"

namespace clearance {

/// Where the rig runs.
enum class RigMode {
  kLocal,   ///< `clearance run` starts rig-plant and rig-scas and stops them at the end
  kAttach,  ///< a rig already on the DDS domain (a lab with real hardware)
  kInProcess,  ///< software in the loop: the plant and SCAS code stepped in this process, no DDS (lockstep)
};

/// How the plant steps.
enum class RigStepMode {
  kLockstep,  ///< step k+1 only after the actuator frame answering step k (deterministic)
  kRealtime,  ///< absolute-deadline loop at plant_rate_hz
};

/// Injected fault kinds; the values equal the rig's FaultKind and the IDL FAULT_* constants.
enum class RigFaultKind : std::uint32_t {
  kNone = 0,
  kSensorFreeze = 1,    ///< sensor channel holds its value
  kSensorDropout = 2,   ///< sensor channel reads 0, valid bit cleared
  kSensorBiasStep = 3,  ///< sensor channel + value (channel unit)
  kActuatorStuck = 4,   ///< actuator holds its position
  kActuatorLoss = 5,    ///< actuator effectiveness times value (0..1)
  kFrameDrop = 6,       ///< sensor frames not published in the window
  kFrameDelay = 7,      ///< actuator commands applied value plant steps late
  kSensorNonfinite = 8, ///< sensor channel reads NaN, valid bit still set
};

inline constexpr int kRigMaxFaults = 8;        ///< faults per run (the rig's IDL bound)
inline constexpr int kRigMaxSensorDelay = 64;  ///< largest sensor / frame delay (plant steps)

/// Sensor model of one plant output (channel units). Plain struct.
struct RigSensorSetting {
  double noise_std = 0.0;  ///< white Gaussian noise standard deviation
  double bias = 0.0;       ///< constant bias
  double quantum = 0.0;    ///< quantisation step; 0 = none
  int delay_steps = 0;     ///< transport delay (plant steps, 0..kRigMaxSensorDelay)
};

/// Actuator model of one plant input (%). Plain struct.
struct RigActuatorSetting {
  double min_pct = -100.0;  ///< position limit low (%)
  double max_pct = 100.0;   ///< position limit high (%)
  double rate_limit = 0.0;  ///< rate limit (%/s); 0 = none
};

/// One fault of `rig.faults` (times in seconds from run start). Plain struct.
struct RigFaultSetting {
  RigFaultKind kind = RigFaultKind::kNone;
  std::string channel;  ///< plant output (sensor faults) or input (actuator faults); "" otherwise
  double start_s = 0.0; ///< onset (s)
  double end_s = 0.0;   ///< end (s); 0 = never ends
  double value = 0.0;   ///< bias (channel unit) | loss factor | delay (plant steps)
  std::optional<YamlView> channel_node;  ///< the channel entry, for located errors
};

/// One rig station of `rig.stations` (docs/hil.md, "Several rig stations"): a rig of its own
/// (plant and SCAS on a DDS domain of their own) that flies a stage's points beside the others.
/// Unset fields take the section's value. Plain struct.
struct RigStationSetting {
  std::string name;                   ///< unique in the campaign: [A-Za-z0-9._-], 1..40 characters
  std::optional<RigMode> mode;        ///< local | attach | inprocess; empty: the section's mode
  int domain = -1;                    ///< DDS domain (unique among the stations); -1: local a leased id, attach 0
  std::string profile;                ///< Fast DDS profile file ("" = --dds-profile or the loopback profile)
  std::string security;               ///< DDS-Security directory ("" = --security / $CLEARRIG_SECURITY_DIR)
  std::optional<YamlView> node;       ///< the entry, for located errors
};

/// The campaign's `rig:` section; the defaults are those of an absent section. Plain struct.
struct RigSection {
  RigMode mode = RigMode::kLocal;     ///< local nodes or an attached rig
  int domain = -1;                    ///< DDS domain; -1: local a free leased id, attach 0
  RigStepMode step = RigStepMode::kLockstep;
  double plant_rate_hz = 1000.0;      ///< plant integration rate (Hz)
  int frame_divider = 1;              ///< sensor frame (SCAS rate) every N plant steps
  double start_s = 0.5;               ///< manoeuvre onset (s from run start)
  double duration_s = 0.0;            ///< pitch steps: flown after the onset; 0 = longest criterion
  std::uint64_t noise_seed = 1;       ///< sensor noise seed
  std::map<std::string, RigSensorSetting> sensors;      ///< by plant output name
  std::map<std::string, RigActuatorSetting> actuators;  ///< by plant input name
  std::vector<RigFaultSetting> faults;                  ///< at most kRigMaxFaults
  int trace_samples = 400;            ///< stored trace rows per run
  double node_timeout_s = 15.0;       ///< wait for both nodes READY (s)
  double progress_timeout_s = 5.0;    ///< longest time without frames (s)
  bool realtime_priority = false;     ///< local nodes try SCHED_FIFO + mlockall
  /// `security: required`: the run refuses to fly without DDS-Security (--security DIR or
  /// CLEARRIG_SECURITY_DIR); `optional` (default): secure when a directory is given.
  bool security_required = false;
  /// `stations`: the rigs a hil stage flies on at once, one point per station at a time; empty
  /// = one station, the section itself (named "rig").
  std::vector<RigStationSetting> stations;
  /// How long a stage waits with every station down before it stores its remaining points as
  /// rig faults and the run ends with exit 1 (s).
  double stations_down_timeout_s = 60.0;
  std::optional<YamlView> node;       ///< the section (for located errors); empty when absent

  /// True for mode attach.
  bool attach() const { return mode == RigMode::kAttach; }
  /// The settings station `i` of `stations` flies with: this section with the station's mode
  /// and domain (its profile and security are the rig's start options, not run settings).
  RigSection ForStation(std::size_t i) const;
};

/// The station name of a rig section without `stations`.
inline constexpr const char* kSingleStationName = "rig";

/// Parses the `rig:` section; an absent or null node gives the defaults. Throws InputError
/// naming file:line:column and the field for every key, value or range problem.
RigSection ParseRigSection(const YamlView& rig);

/// Short names of the fault kinds: sensor_freeze, sensor_dropout, sensor_bias_step,
/// actuator_stuck, actuator_loss, frame_drop, frame_delay ("none" for kNone).
const char* RigFaultKindName(RigFaultKind k);
/// True for the faults on a plant output (freeze, dropout, bias step).
bool IsSensorFault(RigFaultKind k);
/// True for the faults on a plant input (stuck, loss).
bool IsActuatorFault(RigFaultKind k);

}  // namespace clearance
