#pragma once
// Transport-independent rig data: the run configuration (a test point) and the frames exchanged
// each step. The DDS layer converts these to and from the IDL types (rig/convert.h); the
// in-process and record/replay transports carry them directly.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearrig::rig {

inline constexpr int kMaxStates = 16;   ///< largest plant state dimension (IDL bound)
inline constexpr int kMaxInputs = 8;    ///< largest plant input dimension (IDL bound)
inline constexpr int kMaxOutputs = 16;  ///< largest plant output dimension (IDL bound)
inline constexpr int kMaxParams = 16;   ///< largest parameter vector (IDL bound)
inline constexpr int kMaxFaults = 8;    ///< faults per run (IDL bound)
inline constexpr int kMaxGains = 8;     ///< SCAS gains (IDL bound)
inline constexpr int kNameLen = 32;     ///< name bytes incl. NUL (IDL bound)
inline constexpr int kHistBins = 8;     ///< lateness histogram bins (IDL bound)

/// How the plant steps.
enum class StepMode : uint32_t {
  kLockstep = 0,  ///< step k+1 only after the actuator frame answering step k
  kRealtime = 1,  ///< absolute-deadline loop at plant_rate_hz
};

/// Injected fault kinds (values equal the IDL FAULT_* constants).
enum class FaultKind : uint32_t {
  kNone = 0,
  kSensorFreeze = 1,   ///< sensor channel holds its value
  kSensorDropout = 2,  ///< sensor channel reads 0, valid bit cleared
  kSensorBiasStep = 3, ///< sensor channel + value (channel unit)
  kActuatorStuck = 4,  ///< actuator holds its position (%)
  kActuatorLoss = 5,   ///< actuator effectiveness times value (0..1)
  kFrameDrop = 6,      ///< sensor frames not published in the window
  kFrameDelay = 7,     ///< actuator commands applied value plant steps late
  kSensorNonfinite = 8,  ///< sensor channel reads NaN, valid bit still set
};

/// One injected fault. Plain struct.
struct FaultSpec {
  FaultKind kind = FaultKind::kNone;
  int channel = 0;            ///< sensor (output) or actuator (input) index
  uint64_t start_step = 0;    ///< first plant step affected
  uint64_t end_step = 0;      ///< first plant step no longer affected; 0 = never ends
  double value = 0.0;         ///< bias (channel unit) | loss factor (1) | delay (plant steps)
  /// True when the fault is active at plant step k.
  bool ActiveAt(uint64_t k) const { return k >= start_step && (end_step == 0 || k < end_step); }
};

/// Fault injection into the rig itself (not the aircraft): a trace block the plant counts as
/// written but never sends, as a lab link that lost it past reliability would. Tests the
/// driver's trace-integrity rule (such a run is a rig fault, never a verdict). Plain struct.
struct TraceDropInjection {
  int64_t block = -1;  ///< block index in a run (TraceBlock.seq); < 0: no injection
  int runs = 0;        ///< the first `runs` runs of the node are affected; 0: every run
  /// True when block `seq` of the node's `run`-th run (from 1) is dropped.
  bool Drops(uint64_t seq, int run) const {
    return block >= 0 && seq == static_cast<uint64_t>(block) && (runs == 0 || run <= runs);
  }
};
/// Parses "BLOCK[:RUNS]" (BLOCK >= 0, RUNS >= 0). Throws std::invalid_argument naming `what`.
TraceDropInjection ParseTraceDrop(const std::string& text, const std::string& what);

/// Sensor model of one output channel (units of the channel). Plain struct.
struct SensorModel {
  double noise_std = 0.0;  ///< white Gaussian noise standard deviation
  double bias = 0.0;       ///< constant bias
  double quantum = 0.0;    ///< quantisation step; 0 = none
  int delay_steps = 0;     ///< transport delay in plant steps (0..kMaxSensorDelay)
};
inline constexpr int kMaxSensorDelay = 64;  ///< largest sensor delay (plant steps)

/// Actuator model of one input channel (%). Plain struct.
struct ActuatorModel {
  double min_pct = -100.0;    ///< position limit low (%)
  double max_pct = 100.0;     ///< position limit high (%)
  double rate_limit = 0.0;    ///< rate limit (%/s); 0 = none
};

/// Pilot manoeuvre kinds.
enum class ManoeuvreKind : uint32_t { kNone = 0, kPitchStep = 1, kDoublet = 2, kSweep = 3 };

/// Pilot manoeuvre: theta command profile, throttle held. Plain struct.
struct Manoeuvre {
  ManoeuvreKind kind = ManoeuvreKind::kPitchStep;
  double amplitude_rad = 0.05;  ///< theta command amplitude (rad)
  double start_s = 0.1;         ///< start time from run start (s)
  double duration_s = 1.0;      ///< doublet half-period / sweep duration (s)
  double f0_hz = 0.1;           ///< sweep start frequency (Hz)
  double f1_hz = 2.0;           ///< sweep end frequency (Hz)
  double throttle_pct = 0.0;    ///< throttle stick, held (%)
};

inline constexpr int kMaxEffectors = 4;  ///< effectors of the PI+rate law (IDL bound)

/// The PI + rate SCAS law at one test point (seed 002):
///   e = theta_cmd - theta;  u_CAS = k_p e + k_i integral(e dt);
///   u[effector_inputs[j]] = u_CAS + k_rate[j] q;  u[throttle_input] = throttle stick.
/// Gains are the schedule's values at the test point. Plain struct.
struct ScasLaw {
  double k_p = 0.0;                              ///< %/rad
  double k_i = 0.0;                              ///< %/(rad s)
  std::vector<double> k_rate;                    ///< %/(rad/s), one per effector
  std::vector<int> effector_inputs;              ///< plant input index of each effector
  std::vector<std::string> gain_names;           ///< table names of [k_p, k_i, k_rate...] (records)
  int throttle_input = -1;                       ///< plant input fed by the throttle stick; -1 none
  double integrator_limit = 0.0;                 ///< |integral(e dt)| bound (rad s); 0 = unlimited
  std::vector<double> out_min;                   ///< per plant input command limit (%); empty: -100
  std::vector<double> out_max;                   ///< per plant input command limit (%); empty: +100
};

/// A rig run: the test point and how to fly it. Plain struct; validated by ValidateRunConfig.
struct RunConfig {
  uint64_t run_id = 0;
  std::string model_name;      ///< core model name ("qtw")
  std::string point_name;      ///< operating point / test point label
  std::string schedule_name;   ///< SCAS gain schedule name ("baseline")
  double tilt_deg = 0.0;       ///< scheduling variable (deg)
  std::vector<std::pair<std::string, double>> params;  ///< parameter vector by name
  clearance::StateSpace model;  ///< continuous plant at the test point (named channels)
  Eigen::VectorXd x0;           ///< initial state (size n; empty = zeros)
  StepMode mode = StepMode::kLockstep;
  double plant_rate_hz = 1000.0;  ///< integration rate (Hz)
  int frame_divider = 1;          ///< sensor frame every frame_divider plant steps
  uint64_t num_steps = 1000;      ///< plant steps in the run
  uint64_t noise_seed = 1;        ///< sensor noise seed
  std::vector<SensorModel> sensors;      ///< per output (size p; empty = ideal)
  std::vector<ActuatorModel> actuators;  ///< per input (size m; empty = +-100 %)
  std::vector<FaultSpec> faults;
  Manoeuvre manoeuvre;
  ScasLaw law;            ///< the SCAS law at the test point (for the reference SCAS)
  int theta_output = 0;   ///< sensor index of theta (rad)
  int q_output = 0;       ///< sensor index of q (rad/s)

  /// Plant step (s).
  double dt_s() const { return 1.0 / plant_rate_hz; }
  /// Sensor-frame period (ns): the deadline of the frame topics in a real-time run. Plant and
  /// SCAS compute it with this one function so that offered and requested deadlines are equal.
  int64_t frame_period_ns() const {
    return static_cast<int64_t>(1e9 * static_cast<double>(frame_divider) / plant_rate_hz);
  }
};

/// Throws std::invalid_argument naming the field when the configuration is out of the IDL
/// bounds, inconsistent or non-finite. Fills empty x0/sensors/actuators with defaults.
void ValidateRunConfig(RunConfig& config);

/// Run control commands (values equal the IDL CMD_* constants).
enum class RunCommand : uint32_t { kNone = 0, kStart = 1, kStop = 2, kAbort = 3, kReset = 4, kShutdown = 5 };

/// A run-control message. Plain struct.
struct ControlMsg {
  uint64_t run_id = 0;
  uint64_t timestamp_ns = 0;
  uint64_t command_seq = 0;
  RunCommand command = RunCommand::kNone;
};

/// Sensor frame at plant step `step`. Fixed-size, no allocation.
struct SensorSample {
  uint64_t run_id = 0;
  uint64_t step = 0;
  uint64_t timestamp_ns = 0;         ///< write time (ns, CLOCK_MONOTONIC)
  uint64_t timestamp_sample_ns = 0;  ///< sample time (ns)
  uint64_t pilot_step = 0;           ///< step of the pilot command in force
  int num_outputs = 0;
  std::array<double, kMaxOutputs> y{};   ///< measured outputs (channel units)
  uint32_t valid_mask = 0;               ///< bit i: y[i] valid
  std::array<double, kMaxStates> x{};    ///< true state (state units)
  std::array<double, kMaxInputs> u_applied{};  ///< applied actuator positions (%)
};

/// Actuator frame answering sensor step `step`. Fixed-size.
struct ActuatorSample {
  uint64_t run_id = 0;
  uint64_t step = 0;
  uint64_t timestamp_ns = 0;
  uint64_t timestamp_sample_ns = 0;
  int num_inputs = 0;
  std::array<double, kMaxInputs> u_cmd{};  ///< commands (%)
  double e_theta = 0.0;                    ///< pitch error (rad)
  double integrator = 0.0;                 ///< SCAS integrator (rad s)
};

/// Pilot command valid from plant step `step`. Fixed-size.
struct PilotSample {
  uint64_t run_id = 0;
  uint64_t step = 0;
  uint64_t timestamp_ns = 0;
  double theta_cmd_rad = 0.0;  ///< pitch attitude command (rad)
  double throttle_pct = 0.0;   ///< throttle stick (%)
};

/// One trace block of a run as the driver receives it (clearrig/trace): the frames the plant
/// published and took since the previous block. Frames that failed validation are dropped and
/// counted.
struct TraceChunk {
  uint64_t run_id = 0;
  uint64_t seq = 0;                      ///< block index in the run, from 0
  uint64_t steps = 0;                    ///< plant steps measured in the run when it was written
  bool last = false;                     ///< the run's final block
  std::vector<SensorSample> sensors;     ///< sensor frames as published, increasing step
  std::vector<ActuatorSample> actuators; ///< actuator frames as taken by the plant
  std::vector<PilotSample> pilots;       ///< pilot commands as published, increasing step
  int invalid_frames = 0;                ///< frames dropped (non-finite or out of bounds)
};

/// Node lifecycle (values equal the IDL NODE_* constants).
enum class NodeState : uint32_t { kUnconfigured = 0, kReady = 1, kRunning = 2, kFault = 3 };
/// Node kinds (values equal the IDL NODE_KIND_* constants).
enum class NodeKind : uint32_t { kPlant = 0, kScas = 1, kDriver = 2 };

/// Returns "unconfigured", "ready", "running" or "fault".
const char* NodeStateName(NodeState s);

/// Node status and loop statistics. Fixed-size.
struct StatusSample {
  uint32_t node_id = 0;
  NodeKind kind = NodeKind::kPlant;
  std::array<char, kNameLen> name{};
  NodeState state = NodeState::kUnconfigured;
  uint64_t run_id = 0;
  uint64_t step = 0;
  uint64_t timestamp_ns = 0;
  uint64_t loops = 0;
  uint64_t late_loops = 0;
  uint64_t overruns = 0;
  std::array<uint64_t, kHistBins> lateness_hist{};  ///< bins (us): <1,<2,<5,<10,<20,<50,<100,>=100
  double jitter_p50_ns = 0.0;
  double jitter_p99_ns = 0.0;
  uint64_t deadline_misses = 0;  ///< real-time runs: missed frame deadlines this run
  uint32_t fault_code = 0;
  std::array<char, 64> message{};
};

/// Campaign progress. Fixed-size.
struct ProgressSample {
  uint64_t campaign_id = 0;
  uint64_t timestamp_ns = 0;
  std::array<char, kNameLen> method_id{};
  uint32_t points_done = 0;
  uint32_t points_total = 0;
  uint32_t points_failed = 0;
  uint32_t rig_faults = 0;
  double elapsed_s = 0.0;
};

/// Copies `s` into a fixed char array (truncated, NUL-terminated). Real-time safe.
template <std::size_t N>
void CopyName(const std::string& s, std::array<char, N>& out) {
  out.fill('\0');
  for (std::size_t i = 0; i < s.size() && i + 1 < N; ++i) out[i] = s[i];
}
/// The NUL-terminated string in a fixed char array.
template <std::size_t N>
std::string NameOf(const std::array<char, N>& a) {
  std::size_t n = 0;
  while (n < N && a[n] != '\0') ++n;
  return std::string(a.data(), n);
}

/// True when the first `n` values of `a` (at most its size) are finite. Real-time safe.
template <class Array>
bool AllFinite(const Array& a, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n && i < a.size(); ++i) {
    if (!std::isfinite(a[i])) return false;
  }
  return true;
}

/// True when a frame may go on the wire (both transports refuse others): counts in range, every
/// value finite. Real-time safe.
bool WellFormed(const SensorSample& s) noexcept;
bool WellFormed(const ActuatorSample& a) noexcept;
bool WellFormed(const PilotSample& p) noexcept;

/// CLOCK_MONOTONIC now (ns): the rig's frame timestamps.
uint64_t MonotonicNs();

}  // namespace clearrig::rig
