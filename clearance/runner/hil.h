#pragma once
// The rig side of the `hil` method: the plan of manoeuvres a stage flies at each point, the
// judging of a flown run, and something that flies one parameter point on a HIL rig and
// returns the judged run with its trace. The flier is implemented by clearrig::rig::RigFlier
// (rig/), which flies each manoeuvre through a rig port (rig-plant and rig-scas over DDS, or
// the in-process rig) and judges the recorded trace with JudgeFlownRun; the worst verdict over
// a point's runs is WorstOverRuns, for the rig and the model alike. The core never sees DDS.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/campaign/campaign.h"
#include "clearance/criteria/criterion.h"
#include "clearance/runner/evaluator.h"
#include "clearance/results/records.h"

namespace clearance {

/// One run of a plan: the manoeuvre flown and the plan's criteria that judge it. Plain struct.
struct HilPlanRun {
  ManoeuvreSpec manoeuvre;             ///< pitch_step: amplitude and record (tail_s) of its step criteria
  std::vector<std::size_t> criteria;   ///< indices into HilPlan::criteria
};

/// What a hil stage flies at each point. Plain struct.
struct HilPlan {
  std::vector<CriterionPtr> criteria;  ///< the stage's criteria (HilRunRecord::verdicts order)
  std::vector<HilPlanRun> runs;        ///< in flying order
};

/// Builds the plan of `manoeuvres` (in order; `nodes` the matching YAML entries for errors):
/// pitch_step gives one run per distinct step_response amplitude (recorded for the longest
/// duration_s of those criteria); a doublet or sweep one run judged by every criterion that
/// judges its kind. Throws InputError at the entry when no criterion judges a manoeuvre, a
/// criterion cannot judge it (Criterion::CheckManoeuvre) or the list is empty.
HilPlan MakeHilPlan(const CampaignSpec& campaign, const std::vector<ManoeuvreSpec>& manoeuvres,
                    const std::vector<YamlView>& nodes);
/// The plan of a stage without `manoeuvres`: pitch steps for the step_response criteria
/// (empty runs when the campaign has none).
HilPlan DefaultHilPlan(const CampaignSpec& campaign);

/// The plan of hil stage `stage` (its map): its `manoeuvres` (MakeHilPlan), else DefaultHilPlan.
/// Throws InputError located at the stage's entries (no criterion judges a manoeuvre, ...).
HilPlan HilStagePlan(const CampaignSpec& campaign, const YamlView& stage);
/// The points of a hil stage's `named:` list: each the nominal point with the parameters it
/// names, labelled "named#i (k=v, ...)". Throws InputError naming an unknown parameter.
void HilNamedPoints(const CampaignSpec& campaign, const YamlView& list, std::vector<Eigen::VectorXd>* points,
                    std::vector<std::string>* labels);

/// The linear model's command -> response channel at uncertain point u (campaign parameter
/// order), signed for a positive steady-state gain (CommandResponse).
StateSpace ModelCommandResponse(const CampaignSpec& campaign, const Eigen::VectorXd& u);

/// Verdicts of plan run `run`'s criteria (same order as HilPlanRun::criteria) on a flown trace
/// (times from the onset, response = true attitude); `model` = ModelCommandResponse at the
/// point. `metrics_json` (optional) receives {"criterion": {metrics...}, ...}.
std::vector<CriterionVerdict> JudgeFlownRun(const HilPlan& plan, std::size_t run, const ResponseTrace& trace,
                                            const StateSpace& model, std::string* metrics_json);

/// The HIL aggregation rule, one for the rig and the linear model: a criterion judged by
/// several runs of a point keeps its worst verdict over those runs (it passes only when every
/// run passes; its margin is the smallest, std::min order so a NaN margin stays where it was).
/// A criterion no run judged keeps {fail, -1}. Not thread-safe; copyable value type.
class WorstOverRuns {
 public:
  /// Aggregates `criteria` criteria (HilPlan::criteria order).
  explicit WorstOverRuns(std::size_t criteria) : verdicts_(criteria, CriterionVerdict{false, -1.0}), judged_(criteria, false) {}
  /// Adds run verdict `v` of criterion `criterion` (< criteria). Throws std::out_of_range.
  void Add(std::size_t criterion, const CriterionVerdict& v) {
    CriterionVerdict& worst = verdicts_.at(criterion);
    worst = judged_[criterion] ? CriterionVerdict{worst.pass && v.pass, std::min(worst.margin, v.margin)} : v;
    judged_[criterion] = true;
  }
  /// The worst verdict of each criterion so far.
  const std::vector<CriterionVerdict>& verdicts() const { return verdicts_; }

 private:
  std::vector<CriterionVerdict> verdicts_;
  std::vector<bool> judged_;
};

/// The plan flown on the linear model at u: one verdict per plan criterion (the worst over the
/// runs judging it; pitch steps as Criterion::Evaluate, doublets and sweeps simulated at the
/// criterion's dt_s). `runs_json` (optional) receives the per-run verdicts as a JSON array.
Evaluation EvaluatePlanOnModel(const HilPlan& plan, const CampaignSpec& campaign, const Eigen::VectorXd& u,
                               std::string* runs_json);

/// Flies points on a rig. Not thread-safe: the runner flies one point at a time.
class PointFlier {
 public:
  PointFlier() = default;
  PointFlier(const PointFlier&) = delete;
  PointFlier& operator=(const PointFlier&) = delete;
  virtual ~PointFlier() = default;

  /// Flies uncertain point `u` (campaign parameter order), every run of `plan`, and returns the
  /// point's record: verdict pass/fail/rig_fault, margin, one verdict per plan criterion (the
  /// worst over its runs), fault text, details_json (each run's manoeuvre and verdicts),
  /// channel names and the downsampled trace of every run in turn. model_* fields are filled
  /// by the method, not here. Never throws for a rig fault (returns kRigFault); throws
  /// std::invalid_argument for a point the rig cannot fly.
  virtual HilRunRecord Fly(const Eigen::VectorXd& u, const HilPlan& plan) = 0;
  /// True when the rig can fly now: its nodes are up (waits at most `wait` for them). A rig
  /// whose last run ended as a rig fault, or whose nodes never came up, is down until this is
  /// true. The default: always up (a rig without nodes).
  virtual bool WaitUp(std::chrono::milliseconds wait) {
    (void)wait;
    return true;
  }
};

/// One rig station of a campaign (`rig.stations`, docs/hil.md): its name and the flier of its
/// rig. A hil stage flies one point per station at a time, from one queue. Plain struct.
struct RigStation {
  std::string name;             ///< stored with every point it flies (HilRunRecord::station)
  PointFlier* flier = nullptr;  ///< the station's rig
};

}  // namespace clearance
