#pragma once
// Pilot manoeuvres of a hil stage (docs/hil.md): the pitch-attitude command profile flown from
// the onset on, throttle held. The rig's pilot emulation (rig/plant_emulator.h
// ManoeuvreCommand) calls this code; tests/rig checks the flown command sample by sample.
//
//   manoeuvres:
//     - pitch_step                                   # one run per step_response amplitude
//     - {doublet: {amplitude_deg: 3, half_period_s: 1.5, tail_s: 12}}
//     - {sweep: {amplitude_deg: 2, f0_hz: 0.05, f1_hz: 1.5, duration_s: 20, tail_s: 8}}

#include <string>

#include "clearance/util/yaml_view.h"

namespace clearance {

/// Manoeuvre kinds.
enum class ManoeuvreKind {
  kPitchStep,  ///< theta_cmd = A from the onset on
  kDoublet,    ///< +A for half_period_s, then -A for half_period_s, then 0
  kSweep,      ///< linear chirp A sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))) for t in [0, T], then 0
};

/// "pitch_step" | "doublet" | "sweep".
const char* ToString(ManoeuvreKind k);

/// One manoeuvre. Plain struct; times from the onset (s), angles in rad.
struct ManoeuvreSpec {
  ManoeuvreKind kind = ManoeuvreKind::kPitchStep;
  double amplitude_rad = 0.05;  ///< command amplitude (rad); pitch_step: set per step_response criterion
  double half_period_s = 1.0;   ///< doublet: length of each half (s)
  double f0_hz = 0.1;           ///< sweep: start frequency (Hz)
  double f1_hz = 1.0;           ///< sweep: end frequency (Hz)
  double duration_s = 20.0;     ///< sweep: chirp length T (s)
  double tail_s = 0.0;          ///< flown after the input ends (s)

  /// Length of the input (s): doublet 2 half_period_s, sweep duration_s, pitch step 0.
  double input_s() const;
  /// Length of the judged record after the onset (s): input_s() + tail_s.
  double record_s() const { return input_s() + tail_s; }
};

/// theta command (rad) of `m` at time tau_s (s) from the onset (0 before it). Real-time safe.
double ManoeuvreCommand(const ManoeuvreSpec& m, double tau_s) noexcept;

/// Parses one entry of a hil stage's `manoeuvres` list: `pitch_step`, `{doublet: {amplitude_deg,
/// half_period_s[, tail_s]}}` or `{sweep: {amplitude_deg, f0_hz, f1_hz, duration_s[, tail_s]}}`
/// (degrees in the file, radians in the spec). Throws InputError at the offending field.
ManoeuvreSpec ParseManoeuvre(const YamlView& entry);

/// The manoeuvre as a JSON object text ({"kind":..., "amplitude_rad":..., ...}).
std::string ManoeuvreJson(const ManoeuvreSpec& m);

}  // namespace clearance
