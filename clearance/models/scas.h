#pragma once
// The SCAS (control law) interface and the closed-loop assembly.

#include <memory>
#include <string>

#include "clearance/lti/state_space.h"
#include "clearance/models/aircraft_model.h"

namespace clearance::models {

/// A closed loop with named channels, plus the loop-break views the criteria need.
/// Plain value type (copyable, movable).
struct ClosedLoop {
  /// The closed loop. Inputs: pilot commands (QTW "theta_cmd", MH1000 "eta_e_cmd"), exogenous
  /// pass-through plant inputs (QTW "d_th_CP") and, for PI+rate laws, "u_cas_dist" (additive
  /// disturbance at u_CAS). Outputs: every plant output by its plant name, then the SCAS signals
  /// (QTW "e_theta", "u_cas"; both laws: every plant input by its plant name).
  StateSpace system;
  /// SISO loop transfer L(s) broken at the scalar control signal `loop_signal`, sign chosen so the
  /// loop closes by negative unity feedback (1 + L is the return difference): use it for margins.
  /// Empty (0x0) when the law has no scalar loop-break point (multi-input static feedback).
  StateSpace loop;
  /// SISO open-loop plant from the scalar control signal to pitch rate q with no feedback at all
  /// (seed 002 eq. 6, G_q^S = G_q [1 1]^T): the channel the inverse multiplicative uncertainty acts
  /// on. Empty when the law has no scalar control signal.
  StateSpace control_to_rate;
  StateSpace plant;       ///< the open-loop plant the loop was closed around
  StateSpace controller;  ///< continuous controller: inputs [commands..., measured plant outputs...], outputs = plant inputs
  std::string loop_signal;  ///< "u_cas" (PI+rate) or the single control input name (static feedback)
};

/// A control law that can close the loop around a model's plant. Immutable, thread-safe.
class Scas {
 public:
  Scas() = default;
  Scas(const Scas&) = delete;
  Scas& operator=(const Scas&) = delete;
  virtual ~Scas() = default;

  /// Name, e.g. "baseline", "A", "K4", or the campaign's name for a user law.
  virtual const std::string& name() const = 0;
  /// One-line description.
  virtual std::string description() const = 0;
  /// Closes the loop around `plant` (= model.Linearize(p)); p supplies scheduling parameters.
  /// Throws std::invalid_argument when the plant lacks a named channel the law needs.
  virtual ClosedLoop Close(const AircraftModel& model, const StateSpace& plant, const ParamVector& p) const = 0;
};

/// Shared, immutable law handle.
using ScasPtr = std::shared_ptr<const Scas>;

/// model.Linearize(p) closed by scas. Throws what either throws.
ClosedLoop Close(const AircraftModel& model, const Scas& scas, const ParamVector& p);

}  // namespace clearance::models
