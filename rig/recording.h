#pragma once
// Step-indexed recording of a rig run, the driver's rule for judging a run's end, the offline
// sampled-data reference, and replay of a recorded run through the SCAS law. No transport
// (files: rig/recording_file.h).

#include <cstdint>
#include <string>
#include <vector>

#include "rig/rig_types.h"

namespace clearrig::rig {

/// How a run ended.
enum class RunOutcome {
  kCompleted = 0,  ///< all steps flown
  kDiverged = 1,   ///< the plant state left the divergence bound (a control-law failure)
  kRigFault = 2,   ///< a node went silent, refused the run or the run timed out (not the law's fault)
};
/// Returns "completed", "diverged" or "rig_fault".
const char* RunOutcomeName(RunOutcome o);

/// Every frame of one run, in step order. Plain value type.
struct Recording {
  RunConfig config;                      ///< the test point flown
  std::vector<SensorSample> sensors;     ///< sensor frames published, increasing step
  std::vector<ActuatorSample> actuators; ///< actuator frames received, increasing step
  std::vector<PilotSample> pilots;       ///< pilot commands, increasing step
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string message;                   ///< fault or divergence text
};

/// Why `rec`, assembled from a plant's trace, is not a complete record of the first `steps`
/// plant steps of its run; "" when it is. Complete: a sensor frame for every step the plant
/// publishes one (FramePublishedAt), in order, each once; an actuator frame answering each of
/// them, in the same order (the last frame's answer may be missing when `final_answer` is
/// false: a diverged run ends without it); the pilot command each frame names (pilot_step).
/// The reason names the first missing range, e.g. "sensor frames of steps 1386..8100 missing
/// (1386 of 8101 present)".
std::string TraceGaps(const Recording& rec, uint64_t steps, bool final_answer = true);

/// The driver's rule for the end of a run, whatever the transport (RigClient over Fast DDS,
/// InProcessRunPort): from the plant's final fault code and message (rig/node_lifecycle.h) and
/// the steps its last trace block covers, sets `rec`'s outcome to completed or diverged and
/// returns "", or returns why the run is a rig fault and has no verdict: a plant rig fault
/// (SCAS silent, aborted, pilot missing, trace lost, loop stall), a trace that ends before the
/// run's last step, or a gap in it (TraceGaps).
std::string JudgeRunEnd(Recording& rec, uint32_t plant_code, const std::string& plant_msg, uint64_t traced_steps);

/// What a run's trace says about the SCAS host's CLOCK_MONOTONIC minus the plant host's
/// (docs/icd.md "Hosts whose clocks differ"). Plain struct.
struct ClockOffsetBounds {
  bool valid = false;       ///< an answer to at least one frame is in the trace
  bool has_lower = false;   ///< lockstep: a frame written after an answer bounds it from below
  int64_t lo_ns = 0;        ///< offset >= lo_ns (when has_lower)
  int64_t hi_ns = 0;        ///< offset <= hi_ns
};
/// Bounds on the offset theta = SCAS clock - plant clock from causality alone (the method of
/// NTP's offset interval, Mills RFC 5905 sec. 8, with no symmetry assumption): the answer to
/// frame k is written after frame k, so theta <= min_k (t_a(k) - t_s(k)); in lockstep the
/// next frame k' is written after answer k was taken, so theta >= max_k (t_a(k) - t_s(k')).
/// The interval's width is at least the shortest round trip. Timestamps are each writer's
/// timestamp_ns; answers are matched to frames by step.
ClockOffsetBounds ClockOffset(const Recording& rec);

/// The same sampled-data system flown in-process without transport: PlantEmulator and
/// ScasStepper in lockstep (actuator frame k applied from step k on). Throws
/// std::invalid_argument for a bad configuration.
Recording SimulateOffline(const RunConfig& config);

/// Replays a recording through the SCAS law: the actuator frames the law computes from the
/// recorded sensor frames and pilot commands. Throws std::invalid_argument when the recording's
/// configuration is invalid or a sensor frame's pilot command is missing.
std::vector<ActuatorSample> ReplayScas(const Recording& recording);

/// Largest |a - b| over the state, output and applied-input trajectories of two recordings of
/// the same run (infinity when their step sets differ).
double MaxTraceDifference(const Recording& a, const Recording& b);
/// True when the sensor and actuator frames of two recordings are bit-identical (timestamps
/// of writing excluded).
bool BitIdentical(const Recording& a, const Recording& b);

}  // namespace clearrig::rig
