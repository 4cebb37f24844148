#pragma once
// Clearance criteria: each maps a closed loop at one parameter point to pass/fail plus a signed
// margin (> 0 inside the requirement, < 0 outside) so methods can rank worst cases.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/criteria/manoeuvre.h"
#include "clearance/lti/state_space.h"
#include "clearance/models/scas.h"
#include "clearance/geometry/d_region.h"
#include "clearance/results/records.h"

namespace clearance {

/// A response trace: a command and the attitude response sampled at the same times. Produced by
/// simulating the linear closed loop or by flying the point on the rig.
struct ResponseTrace {
  std::vector<double> time_s;    ///< sample times (s), increasing, starting at 0
  std::vector<double> command;   ///< command (rad) at each sample (theta_cmd)
  std::vector<double> response;  ///< response (rad) at each sample (theta)
};

/// What criteria see of one evaluated point. `poles` are always filled; `loop` only when some
/// criterion needs_loop(); `weight` looks up a named performance weight at this point.
struct LoopPoint {
  Eigen::VectorXcd poles;                         ///< closed-loop eigenvalues (rad/s)
  const models::ClosedLoop* loop = nullptr;       ///< closed loop with named channels (may be null)
  const Eigen::VectorXd* params = nullptr;        ///< full model parameter vector
  std::function<StateSpace(const std::string&)> weight;  ///< named W_S at this point (may be empty)
  std::string command_input;    ///< closed-loop input of the pilot command, e.g. "theta_cmd"
  std::string response_output;  ///< closed-loop output of the attitude response, e.g. "theta"
  std::string error_output;     ///< closed-loop output of the tracking error, e.g. "e_theta" ("" if none)
};

/// One clearance requirement. Immutable after construction and thread-safe (Evaluate is const).
class Criterion {
 public:
  Criterion() = default;
  Criterion(const Criterion&) = delete;
  Criterion& operator=(const Criterion&) = delete;
  virtual ~Criterion() = default;

  /// Name from the campaign (unique within it).
  virtual const std::string& name() const = 0;
  /// Type keyword: d_region, modal, margins, bandwidth, weighted_sensitivity, step_response.
  virtual std::string type() const = 0;
  /// Unit of the margin ("1/s", "-" for fractions of the requirement, ...).
  virtual std::string margin_unit() const = 0;
  /// True when Evaluate needs LoopPoint::loop (not only the poles).
  virtual bool needs_loop() const = 0;
  /// Verdict on the linear closed loop. Throws std::invalid_argument when the loop lacks a
  /// channel the criterion needs (a setup error, reported before a campaign runs).
  virtual CriterionVerdict Evaluate(const LoopPoint& point) const = 0;
  /// True when the criterion judges a step-response trace (step_response); see also judges().
  virtual bool time_domain() const { return false; }
  /// Verdict on a flown/simulated step trace; only for time_domain() criteria (throws otherwise).
  virtual CriterionVerdict EvaluateTrace(const ResponseTrace& trace) const;
  /// The D region of a d_region criterion (for the polynomial method), else nullptr.
  virtual const geometry::DRegion* d_region() const { return nullptr; }
  /// The manoeuvre a time-domain criterion wants: step amplitude (rad) and duration (s).
  virtual double step_amplitude_rad() const { return 0.0; }
  /// Duration of the simulated/flown manoeuvre (s).
  virtual double duration_s() const { return 0.0; }

  /// True when the criterion judges flown manoeuvres of kind `k` in a hil stage (step_response:
  /// pitch_step; doublet_response: doublet; frequency_response: sweep).
  virtual bool judges(ManoeuvreKind /*k*/) const { return false; }
  /// True when the criterion is judged only on a hil stage's manoeuvres (doublet, sweep): the
  /// model-only stages (nominal, grid, probabilistic, ...) skip it.
  virtual bool manoeuvre_only() const { return false; }
  /// Why this criterion cannot judge manoeuvre `m` (e.g. a return time longer than the record, a
  /// frequency outside the sweep band), or "" when it can. Checked when a hil stage is built.
  virtual std::string CheckManoeuvre(const ManoeuvreSpec& /*m*/) const { return ""; }
  /// Verdict on a trace of manoeuvre `m` (times from the onset). `model` is the linear model's
  /// command -> response at the same point (criteria comparing with it need it; may be null
  /// otherwise). When `metrics_json` is given it receives the metrics as a JSON object text.
  /// Default: EvaluateTrace(trace). Throws std::logic_error when the criterion does not judge m.
  virtual CriterionVerdict EvaluateManoeuvre(const ResponseTrace& trace, const ManoeuvreSpec& m,
                                             const StateSpace* model, std::string* metrics_json) const;
  /// Verdict of the linear closed loop flying manoeuvre `m` (simulated exactly at the criterion's
  /// dt_s). Default: Evaluate(point). An unstable loop fails with margin -1.
  virtual CriterionVerdict EvaluateManoeuvreOnModel(const LoopPoint& point, const ManoeuvreSpec& m,
                                                    std::string* metrics_json) const;
};

using CriterionPtr = std::shared_ptr<const Criterion>;

/// Simulates the closed-loop step response from `command_input` to `response_output` of the
/// loop (exact ZOH at dt_s), step of `amplitude` at t = 0. Throws std::invalid_argument when a
/// channel is missing.
ResponseTrace SimulateStep(const models::ClosedLoop& loop, const std::string& command_input,
                           const std::string& response_output, double amplitude, double duration_s,
                           double dt_s);

/// The SISO command -> response channel of the loop, signed so that its steady-state gain is
/// positive (a nose-up command gives a nose-up response whatever the effector sign convention).
/// Throws std::invalid_argument when a channel is missing.
StateSpace CommandResponse(const models::ClosedLoop& loop, const std::string& command_input,
                           const std::string& response_output);

/// Simulates the SISO system `siso` (zero initial state) flying manoeuvre `m` for record_s
/// seconds, command sampled every dt_s and held between samples (exact ZOH). Times from the
/// onset. Throws std::invalid_argument for a non-SISO system or dt_s <= 0.
ResponseTrace SimulateManoeuvre(const StateSpace& siso, const ManoeuvreSpec& m, double record_s, double dt_s);

}  // namespace clearance
