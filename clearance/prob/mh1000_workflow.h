#pragma once
// The seed 000 MH1000 workflow end to end: RGS (flight speed and mass critical) and PP for the
// gains, RSRA (modal spec S_RSRA = S_RGS without spreads) and RPRA (MIL-HDBK-1797 pitch
// bandwidth / phase delay, S_RPRA) for every candidate including the paper's Table 4 gains,
// probability degradation curves over rho, and the Eq. 23-25 selection.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/models/mh1000_model.h"
#include "clearance/prob/degradation.h"
#include "clearance/prob/modal_spec.h"
#include "clearance/prob/parameter_space.h"
#include "clearance/prob/pole_placement.h"
#include "clearance/prob/rgs.h"
#include "clearance/prob/rsra.h"

namespace clearance::prob {

/// S_RPRA of seed 000 Eq. 22. Plain data; defaults are the paper's values.
struct PitchPerformanceSpec {
  Range bandwidth_rad_s{2.5, 5.0};  ///< MIL-HDBK-1797 pitch-attitude bandwidth (rad/s)
  double max_phase_delay_s = 0.05;  ///< phase delay tau_p upper limit (s); lower limit 0
  /// Frequency grid of the bandwidth search (rad/s, points per decade); crossings are refined
  /// by bisection inside lti's ComputePitchBandwidth.
  double w_min_rad_s = 0.1;
  double w_max_rad_s = 60.0;
  int points_per_decade = 20;
};

/// Closed-loop figures of one gain on one parameter vector.
struct Mh1000ClosedLoop {
  TwoModes modes;                 ///< short-period / phugoid frequencies and dampings
  double bandwidth_rad_s = 0.0;   ///< pitch bandwidth of theta / (-v), u = -K x + v
  double phase_delay_s = 0.0;     ///< tau_p (s); 0 when the phase never reaches -180 deg
};

/// Criterion names of the evaluator, in verdict order: {"S_RSRA", "S_RPRA"}.
std::vector<std::string> Mh1000CriterionNames();
/// The workflow's name in a campaign's probabilistic stage (`workflow: mh1000`).
inline constexpr const char* kMh1000Workflow = "mh1000";

/// Closed-loop figures at parameter vector pi (model order, SI). Throws std::invalid_argument
/// when pi has the wrong size; lti exceptions propagate.
Mh1000ClosedLoop EvaluateMh1000(const models::Mh1000Model& model, const Eigen::RowVector4d& k,
                                const Eigen::VectorXd& pi, const PitchPerformanceSpec& perf);

/// Per-thread evaluators of {S_RSRA, S_RPRA} for u = -K x on the model. S_RSRA margin: that of
/// EvaluateModes; S_RPRA margin: min(bandwidth range margin, (tau_max - tau_p) / (tau_max / 2)).
/// With `performance` false, S_RPRA is skipped and reported as a pass with margin 1 (modal-only
/// runs, e.g. the benchmark). The model must outlive the factory.
EvaluatorFactory Mh1000Evaluator(const models::Mh1000Model& model, const Eigen::RowVector4d& k,
                                 const ModalSpec& modal, const PitchPerformanceSpec& perf, bool performance = true);

/// The probabilistic parameter space of a model: uniform, Gaussian (unbounded) or fixed per
/// ParameterInfo, nominal values kept.
ParameterSpace ParameterSpaceFromModel(const models::AircraftModel& model);

/// A box of gains around Table 4 used by RGS (the paper does not print its box): per entry the
/// hull of the six Table 4 gains widened by 100 % of its width on each side. Documented in
/// docs/results/mh1000.md.
GainBox Mh1000DefaultGainBox(const models::Mh1000Data& data);

/// Settings of the workflow. Plain data; defaults reproduce the paper's settings.
struct Mh1000WorkflowOptions {
  std::uint64_t seed = 2009;          ///< campaign seed (parameter and gain samples)
  int jobs = 1;                       ///< worker threads; results do not depend on it
  SampleSizeSpec samples{0, 0.0145, 0.0145};  ///< RSRA/RPRA N (Chernoff, natural log: 11717)
  RgsOptions rgs;                     ///< epsilon 4e-5, delta 3e-4 (N_K = 202790)
  GainBox gain_box;                   ///< empty: Mh1000DefaultGainBox
  std::vector<std::string> critical = {"flight_speed_mps", "mass_kg"};  ///< RGS critical parameters
  int max_rgs_candidates = 5;         ///< RGS successes analysed (highest S_RGS margin first)
  std::vector<ModeTarget> pp_targets = {{5.0, 0.7}, {1.25, 0.2}};  ///< Eq. 20
  std::vector<double> rhos = {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0, 1.125, 1.25, 1.375, 1.5};
  int amplified_count = 7;            ///< parameters 0..6 amplified by rho, the rest frozen (sec. 4.2.1)
  SelectionWeights weights;           ///< Eq. 23 weights and rho1, rho2
  ModalSpec modal;                    ///< S_RGS (and S_RSRA without spreads)
  PitchPerformanceSpec performance;   ///< S_RPRA
  double confidence = 0.95;           ///< Clopper-Pearson confidence
  int keep_worst = 10;                ///< worst failing samples kept per criterion
  bool include_table4 = true;         ///< analyse the paper's K1..K5 and KPP too
};

/// Everything found for one candidate gain.
struct Mh1000Candidate {
  std::string name;            ///< "RGS1".., "PP", or the Table 4 name prefixed "paper_" ("paper_K4")
  std::string origin;          ///< "rgs", "pp" or "table4"
  Eigen::RowVector4d gain;     ///< K, u = -K x
  Mh1000ClosedLoop nominal;    ///< closed loop at the nominal parameters
  CriterionVerdict s_rgs;      ///< S_RGS on the critical vertices
  RsraResult full;             ///< RSRA/RPRA at rho = 1 with all 16 parameters random (Table 5)
  DegradationCurve curve;      ///< degradation curve, aero data frozen (Figs. 1-2)
};

/// Outcome of the workflow.
struct Mh1000WorkflowResult {
  RgsResult rgs;                         ///< Algorithm 1 outcome (all successes)
  Eigen::RowVector4d k_pp;               ///< Algorithm 2 gain on the nominal model
  std::vector<Mh1000Candidate> candidates;  ///< analysed candidates
  Selection selection;                   ///< Eq. 25 over every candidate
  Selection selection_table4;            ///< Eq. 25 over the paper's set {K1..K5} (empty if excluded)
  std::int64_t evaluations = 0;          ///< closed-loop evaluations in RSRA/RPRA
  double seconds_rgs = 0.0;              ///< wall time of RGS
  double seconds_analysis = 0.0;         ///< wall time of RSRA/RPRA and the curves
};

/// Runs the workflow. Throws std::invalid_argument for bad options (unknown critical parameter,
/// bad sample sizes) and propagates evaluator errors.
Mh1000WorkflowResult RunMh1000Workflow(const models::Mh1000Model& model, const Mh1000WorkflowOptions& options);

}  // namespace clearance::prob
