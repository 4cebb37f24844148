// The `polynomial` method stage: parameter-space D-stability maps (seed 001) over chosen axes.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "clearance/criteria/library.h"
#include "clearance/lti/charpoly.h"
#include "clearance/poly/polynomial_method.h"
#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

class PolynomialStage final : public Method {
 public:
  PolynomialStage(const StageSpec& s, const CampaignSpec& c) {
    const YamlView& n = s.node;
    const std::vector<std::string> axes = ParseAxes(n, c);
    if (axes.size() < 1 || axes.size() > 6) throw n.Error("the polynomial method maps 1 to 6 axes, got " + std::to_string(axes.size()));
    for (const auto& name : axes) {
      // The map's box is the subspace of these parameters, which has no repeated name.
      if (std::find(axes.begin(), axes.end(), name) - axes.begin() != static_cast<std::ptrdiff_t>(axes_.size())) {
        throw n.Get("axes").Error("axis '" + name + "' is given twice");
      }
      axes_.push_back(c.space.Index(name));
    }
    if (auto r = n.Find("region")) {
      region_ = ParseDRegion(*r);
      criterion_ = n.String("criterion_name", "d_region");
    } else {
      criterion_ = n.String("criterion", "");
      if (criterion_.empty()) throw n.Error("give 'region' (a D region) or 'criterion' (the name of a d_region criterion)");
      const auto names = c.CriterionNames();
      if (std::find(names.begin(), names.end(), criterion_) == names.end()) n.Get("criterion").AsEnum(names);
      const Criterion& cr = *c.criteria[static_cast<std::size_t>(c.CriterionIndex(criterion_))];
      if (cr.d_region() == nullptr) throw n.Get("criterion").Error("criterion '" + criterion_ + "' is not of type d_region");
      region_ = *cr.d_region();
    }
    opt_.eps1 = n.Double("eps1", opt_.eps1);
    opt_.d_eps = n.Double("d_eps", opt_.d_eps);
    opt_.eps2 = n.Double("eps2", opt_.eps2);
    if (!(opt_.eps2 > 0 && opt_.eps2 <= opt_.eps1 && opt_.eps1 < 1)) throw n.Error("expected 0 < eps2 <= eps1 < 1");
    if (!(opt_.d_eps > 0)) throw n.Get("d_eps").Error("expected d_eps > 0");
    opt_.validate_cleared = n.Bool("validate", true);
    opt_.validation_interior_points = static_cast<int>(n.Int("interior_points", opt_.validation_interior_points, 0, 64));
    opt_.max_evaluations = static_cast<int>(n.Int("max_evaluations", opt_.max_evaluations, 10, 10000000));
    opt_.min_cleared_side = n.Double("min_cleared_side", opt_.min_cleared_side);
    if (!(opt_.min_cleared_side >= 0)) throw n.Get("min_cleared_side").Error("expected min_cleared_side >= 0 (units of eps1; 0 = validate every certified box)");
    opt_.rouche_ratio = n.Double("rouche_ratio", opt_.rouche_ratio);
    if (!(opt_.rouche_ratio >= 0 && opt_.rouche_ratio < 1)) throw n.Get("rouche_ratio").Error("expected 0 <= rouche_ratio < 1 (0 = off)");
    n.Finish();
    JsonWriter w;
    w.BeginObject().Key("axes").Strings(axes).Key("region").String(region_.Describe());
    w.Key("criterion").String(criterion_).Key("eps1").Number(opt_.eps1).Key("d_eps").Number(opt_.d_eps);
    w.Key("eps2").Number(opt_.eps2).Key("validate").Bool(opt_.validate_cleared);
    w.Key("min_cleared_side").Number(opt_.min_cleared_side).Key("rouche_ratio").Number(opt_.rouche_ratio).EndObject();
    settings_ = w.str();
  }
  std::int64_t PlannedEvaluations() const override { return 0; }
  std::string SettingsJson() const override { return settings_; }
  std::vector<std::string> StageCriteria(const CampaignSpec&) const override { return {criterion_}; }
  std::int64_t worst_kept() const override { return 20; }

  StageOutcome Run(StageContext& ctx) override {
    StageOutcome out = NewOutcome(ctx, MethodKind::kPolynomial);
    const CampaignSpec& c = ctx.campaign;
    const Eigen::VectorXd nominal = c.space.Nominal();
    auto full = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd u = nominal;
      for (std::size_t a = 0; a < axes_.size(); ++a) u(axes_[a]) = x(static_cast<Eigen::Index>(a));
      return u;
    };
    // Characteristic polynomial of the closed loop at the point (Hessenberg + La Budde, lti).
    auto coefficients = [&](const Eigen::VectorXd& x) {
      const models::ClosedLoop loop = models::Close(*c.model, *c.scas, c.ToModel(full(x)));
      return CharPoly(loop.system.a);
    };
    const poly::PolynomialResult r = poly::RunPolynomialMethod(coefficients, c.space.Subspace(axes_), region_, opt_);

    std::vector<SampleRecord> samples;
    samples.reserve(r.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      const auto& p = r.points[i];
      const Eigen::VectorXd u = full(p.params);
      SampleRecord s;
      s.index = static_cast<std::int64_t>(i);
      s.params.assign(u.data(), u.data() + u.size());
      const double m = p.defined ? p.margin : -1e300;
      s.verdicts = {{p.in_d, m}};
      s.pass = p.in_d;
      s.min_margin = m;
      samples.push_back(std::move(s));
    }
    ctx.sink.WriteSamples(ctx.stage_id, samples);
    std::vector<BoxRecord> boxes;
    boxes.reserve(r.boxes.size());
    for (std::size_t i = 0; i < r.boxes.size(); ++i) {
      const auto& b = r.boxes[i];
      BoxRecord rec;
      rec.index = static_cast<std::int64_t>(i);
      const Eigen::VectorXd lo = full(b.lower), hi = full(b.upper);
      rec.lo.assign(lo.data(), lo.data() + lo.size());
      rec.hi.assign(hi.data(), hi.data() + hi.size());
      rec.label = b.label;
      rec.margin = b.centre_margin;
      rec.fit_error = b.fit_error;
      rec.depth = b.depth;
      boxes.push_back(std::move(rec));
    }
    ctx.sink.WriteBoxes(ctx.stage_id, boxes);
    if (ctx.progress) ctx.progress(ctx.stage.name, r.evaluations, r.evaluations);
    out.worst_cases = ctx.sink.WorstSamples(ctx.stage_id, worst_kept());
    JsonWriter w;
    w.BeginObject();
    w.Key("evaluations").Int(r.evaluations).Key("fit_evaluations").Int(r.fit_evaluations);
    w.Key("refit_evaluations").Int(r.refit_evaluations);
    w.Key("validation_evaluations").Int(r.validation_evaluations).Key("validation_failures").Int(r.validation_failures);
    w.Key("validation_interior_evaluations").Int(r.validation_interior_evaluations);
    w.Key("boxes").Int(static_cast<long long>(r.boxes.size())).Key("partition_boxes").Int(r.partition_boxes);
    w.Key("cleared_fraction").Number(r.Fraction(BoxLabel::kCleared));
    w.Key("not_cleared_fraction").Number(r.Fraction(BoxLabel::kNotCleared));
    w.Key("undetermined_fraction").Number(r.Fraction(BoxLabel::kUndetermined));
    w.Key("budget_exhausted").Bool(r.budget_exhausted);
    // The equivalent full grid at the eps2 resolution (seed 001 compares against it).
    double grid = 1;
    for (std::size_t a = 0; a < axes_.size(); ++a) grid *= std::floor(1.0 / opt_.eps2 + 0.5) + 1;
    w.Key("equivalent_grid_evaluations").Number(grid);
    w.EndObject();
    out.summary_json = w.str();
    out.evaluations = r.evaluations;
    out.criteria_pass = {{criterion_, r.Fraction(BoxLabel::kCleared) >= 1.0 - 1e-12}};
    return out;
  }

 private:
  std::vector<int> axes_;
  geometry::DRegion region_;
  std::string criterion_;
  poly::PolynomialOptions opt_;
  std::string settings_;
};

}  // namespace

MethodPtr MakePolynomialMethod(const StageSpec& s, const CampaignSpec& c) {
  return std::make_unique<PolynomialStage>(s, c);
}

}  // namespace clearance
