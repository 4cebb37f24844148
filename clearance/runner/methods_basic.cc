// The conventional methods: `nominal` (one evaluation) and `grid` (full-factorial gridding).
#include <cmath>
#include <algorithm>
#include <mutex>

#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

// Per-criterion pass counts accumulated over batches.
struct Tally {
  std::vector<std::int64_t> passes;
  std::int64_t all = 0, n = 0;
  double min_margin = INFINITY;
  void Write(JsonWriter& w, const std::vector<std::string>& names) const {
    w.Key("evaluated").Int(n).Key("passed").Int(all);
    w.Key("pass_fraction").Number(n ? static_cast<double>(all) / static_cast<double>(n) : NAN);
    w.Key("min_margin").Number(min_margin);
    w.Key("criteria").BeginObject();
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::int64_t p = k < passes.size() ? passes[k] : 0;
      w.Key(names[k]).BeginObject().Key("passed").Int(p);
      w.Key("pass_fraction").Number(n ? static_cast<double>(p) / static_cast<double>(n) : NAN).EndObject();
    }
    w.EndObject();
  }
  // Exact tally of everything stored for the stage (also after a resume): every stored sample
  // not among the failing ones passed every criterion.
  static Tally FromSink(StageContext& ctx, std::size_t num_criteria) {
    Tally t;
    t.n = static_cast<std::int64_t>(ctx.sink.StoredSampleIndices(ctx.stage_id).size());
    const auto failing = ctx.sink.WorstSamples(ctx.stage_id, std::max<std::int64_t>(1, t.n));
    t.passes.assign(num_criteria, t.n);
    t.all = t.n - static_cast<std::int64_t>(failing.size());
    t.min_margin = failing.empty() ? INFINITY : failing.front().min_margin;
    for (const auto& r : failing)
      for (std::size_t k = 0; k < r.verdicts.size() && k < num_criteria; ++k) t.passes[k] -= r.verdicts[k].pass ? 0 : 1;
    return t;
  }
  // The same tally accumulated from the records a fresh run writes (no read-back): samples are
  // counted once each (a fresh stage stores every index exactly once), min_margin is the lowest
  // failing margin with an unknown (NaN) one ranking lowest, as WorstSamples orders them.
  void Add(const std::vector<SampleRecord>& records, std::size_t num_criteria) {
    if (passes.size() != num_criteria) passes.assign(num_criteria, 0);
    for (const auto& r : records) {
      ++n;
      for (auto& p : passes) ++p;
      if (r.pass) {
        ++all;
        continue;
      }
      for (std::size_t k = 0; k < r.verdicts.size() && k < num_criteria; ++k) passes[k] -= r.verdicts[k].pass ? 0 : 1;
      if (std::isnan(r.min_margin) || std::isnan(min_margin)) min_margin = NAN;
      else min_margin = std::min(min_margin, r.min_margin);
    }
  }
  std::vector<std::pair<std::string, bool>> CriteriaPass(const std::vector<std::string>& names) const {
    std::vector<std::pair<std::string, bool>> out;
    for (std::size_t k = 0; k < names.size(); ++k) out.emplace_back(names[k], k < passes.size() && passes[k] == n);
    return out;
  }
};

class NominalMethod final : public Method {
 public:
  explicit NominalMethod(const StageSpec& s) { s.node.Finish(); }
  std::int64_t PlannedEvaluations() const override { return 1; }
  std::string SettingsJson() const override { return "{}"; }
  StageOutcome Run(StageContext& ctx) override {
    const Eigen::VectorXd nominal = ctx.campaign.space.Nominal();
    const bool done = EvaluateIndexed(ctx, ctx.evaluator, 1, [&](std::int64_t) { return nominal; }, nullptr);
    StageOutcome out = Summarize(ctx);
    out.status = done ? StageStatus::kCompleted : StageStatus::kInterrupted;
    return out;
  }
  StageOutcome Summarize(StageContext& ctx) override {
    StageOutcome out = NewOutcome(ctx, MethodKind::kNominal);
    const Eigen::VectorXd nominal = ctx.campaign.space.Nominal();
    const Tally tally = Tally::FromSink(ctx, ctx.evaluator.criterion_names().size());
    out.worst_cases = ctx.sink.WorstSamples(ctx.stage_id, 1);
    JsonWriter w;
    w.BeginObject();
    tally.Write(w, ctx.evaluator.criterion_names());
    w.Key("point").Numbers(std::vector<double>(nominal.data(), nominal.data() + nominal.size()));
    w.EndObject();
    out.summary_json = w.str();
    out.evaluations = tally.n;
    out.criteria_pass = tally.CriteriaPass(ctx.evaluator.criterion_names());
    return out;
  }
};

// Full-factorial grid over chosen axes; sample index = mixed-radix node index, first axis fastest.
class GridMethod final : public Method {
 public:
  GridMethod(const StageSpec& s, const CampaignSpec& c) {
    const YamlView& n = s.node;
    const std::vector<std::string> axes = ParseAxes(n, c);
    const long long points = n.Int("points", 17, 2, 100000);
    keep_worst_ = static_cast<std::size_t>(n.Int("keep_worst", 20, 0, 10000));
    batch_ = n.Int("batch", 2048, 1, 1000000);
    total_ = 1;
    for (const auto& name : axes) {
      axes_.push_back(c.space.Index(name));
      points_.push_back(static_cast<int>(points));
      total_ *= points;
      if (total_ > 100000000) throw n.Get("points").Error("the grid has more than 1e8 nodes");
    }
    n.Finish();
    JsonWriter w;
    w.BeginObject().Key("axes").Strings(axes).Key("points").Int(points).Key("keep_worst").Int(static_cast<long long>(keep_worst_)).EndObject();
    settings_ = w.str();
  }
  std::int64_t PlannedEvaluations() const override { return total_; }
  std::string SettingsJson() const override { return settings_; }
  ShardRole shard_role() const override { return ShardRole::kSplit; }  // by node index

  StageOutcome Run(StageContext& ctx) override {
    StageOutcome out = NewOutcome(ctx, MethodKind::kGrid);
    const auto& space = ctx.campaign.space;
    const Eigen::VectorXd nominal = space.Nominal();
    auto point = [&](std::int64_t index) {
      Eigen::VectorXd u = nominal;
      std::int64_t rest = index;
      for (std::size_t a = 0; a < axes_.size(); ++a) {
        const int n = points_[a];
        const int k = static_cast<int>(rest % n);
        rest /= n;
        const auto& d = space.parameter(axes_[a]).distribution;
        u(axes_[a]) = d.BoxLo() + (d.BoxHi() - d.BoxLo()) * k / (n - 1);
      }
      return u;
    };
    // A fresh stage tallies what it writes; a resumed one reads the exact tally back from the
    // store (it includes batches stored by the earlier run).
    const std::size_t nc = ctx.evaluator.criterion_names().size();
    const bool fresh = ctx.stored_samples.empty();
    Tally tally;
    tally.passes.assign(nc, 0);
    const bool done = EvaluateIndexed(ctx, ctx.evaluator, total_, point, [&](const std::vector<SampleRecord>& batch) {
      if (fresh) tally.Add(batch, nc);
    }, batch_);
    if (!fresh) tally = Tally::FromSink(ctx, nc);
    out = Outcome(ctx, tally);
    out.status = done ? StageStatus::kCompleted : StageStatus::kInterrupted;
    return out;
  }
  // Every node stored (this run, an earlier one or the merged shards): the exact tally.
  StageOutcome Summarize(StageContext& ctx) override {
    return Outcome(ctx, Tally::FromSink(ctx, ctx.evaluator.criterion_names().size()));
  }

 private:
  StageOutcome Outcome(StageContext& ctx, const Tally& tally) const {
    StageOutcome out = NewOutcome(ctx, MethodKind::kGrid);
    out.worst_cases = ctx.sink.WorstSamples(ctx.stage_id, static_cast<std::int64_t>(keep_worst_));
    JsonWriter w;
    w.BeginObject();
    w.Key("nodes").Int(total_);
    tally.Write(w, ctx.evaluator.criterion_names());
    w.EndObject();
    out.summary_json = w.str();
    out.evaluations = tally.n;
    out.criteria_pass = tally.CriteriaPass(ctx.evaluator.criterion_names());
    return out;
  }

  std::vector<int> axes_;
  std::vector<int> points_;
  std::int64_t total_ = 0;
  std::size_t keep_worst_ = 20;
  std::int64_t batch_ = 2048;  ///< samples per stored transaction
  std::string settings_;
};

}  // namespace

MethodPtr MakeNominalMethod(const StageSpec& s, const CampaignSpec&) {
  return std::make_unique<NominalMethod>(s);
}
MethodPtr MakeGridMethod(const StageSpec& s, const CampaignSpec& c) {
  return std::make_unique<GridMethod>(s, c);
}

}  // namespace clearance
