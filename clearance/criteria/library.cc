#include "clearance/criteria/library.h"

#include <algorithm>
#include <cctype>
#include <tuple>
#include <cmath>
#include <limits>

#include "clearance/criteria/manoeuvre_criteria.h"
#include "clearance/lti/freq_response.h"
#include "clearance/lti/hinf.h"
#include "clearance/lti/interconnect.h"
#include "clearance/lti/margins.h"
#include "clearance/lti/modal.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Signed distance of v to the window [lo, hi] as a fraction of the width (> 0 inside).
double WindowMargin(double v, double lo, double hi) {
  if (!std::isfinite(v)) return -1.0;
  const double width = hi - lo;
  if (width <= 0) return v >= lo && v <= hi ? 0.0 : -std::abs(v - lo);
  return std::min(v - lo, hi - v) / width;
}

class Base : public Criterion {
 public:
  explicit Base(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }

 private:
  std::string name_;
};

class DRegionCriterion final : public Base {
 public:
  DRegionCriterion(std::string name, geometry::DRegion region) : Base(std::move(name)), region_(std::move(region)) {}
  std::string type() const override { return "d_region"; }
  std::string margin_unit() const override { return "1/s"; }
  bool needs_loop() const override { return false; }
  const geometry::DRegion* d_region() const override { return &region_; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const double m = region_.WorstMargin(point.poles);
    return {m > 0.0, m};
  }

 private:
  geometry::DRegion region_;
};

class ModalCriterion final : public Base {
 public:
  ModalCriterion(std::string name, std::vector<ModeWindow> windows)
      : Base(std::move(name)), windows_(std::move(windows)) {}
  std::string type() const override { return "modal"; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return false; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const std::vector<Mode> modes = ClassifyModes(point.poles);
    double margin = kInf;
    for (const ModeWindow& w : windows_) {
      const Mode* mode = FindMode(modes, w.mode == "short_period" ? ModeKind::kShortPeriod : ModeKind::kPhugoid);
      if (mode == nullptr) {
        margin = std::min(margin, -1.0);
        continue;
      }
      if (w.has_wn) margin = std::min(margin, WindowMargin(mode->wn_rad_s, w.wn_min_rad_s, w.wn_max_rad_s));
      if (w.has_zeta) margin = std::min(margin, WindowMargin(mode->zeta, w.zeta_min, w.zeta_max));
    }
    if (!std::isfinite(margin)) margin = 1.0;
    return {margin >= 0.0, margin};
  }

 private:
  std::vector<ModeWindow> windows_;
};

// Frequency grid of the margin and bandwidth criteria: 50 points per decade, every crossing then
// refined by root finding (lti/margins.h); model show uses the default 200 per decade.
MarginOptions CriterionGrid() {
  MarginOptions o;
  o.points_per_decade = 50;
  return o;
}

const models::ClosedLoop& RequireLoop(const LoopPoint& point, const std::string& who) {
  if (point.loop == nullptr) throw std::logic_error("criterion '" + who + "' needs the closed loop");
  return *point.loop;
}

class MarginsCriterion final : public Base {
 public:
  MarginsCriterion(std::string name, double gm_db, double pm_deg)
      : Base(std::move(name)), gm_db_(gm_db), pm_deg_(pm_deg) {}
  std::string type() const override { return "margins"; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return true; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const models::ClosedLoop& loop = RequireLoop(point, name());
    if (loop.loop.num_states() == 0 && loop.loop.num_inputs() == 0)
      throw std::invalid_argument("criterion '" + name() + "': the control law has no scalar loop-break point");
    if (!IsStable(loop.system.a)) return {false, -1.0};
    const Margins m = ComputeMargins(loop.loop, CriterionGrid());
    const double gm = m.gain_margin_infinite() ? kInf : m.gain_margin_db;
    const double pm = m.phase_margin_infinite() ? kInf : m.phase_margin_deg;
    double margin = std::min(gm_db_ > 0 ? (gm - gm_db_) / gm_db_ : gm - gm_db_,
                             pm_deg_ > 0 ? (pm - pm_deg_) / pm_deg_ : pm - pm_deg_);
    if (!std::isfinite(margin)) margin = margin > 0 ? 1e3 : -1.0;
    return {margin >= 0.0, margin};
  }

 private:
  double gm_db_, pm_deg_;
};

// The attitude response to the pilot command, signed so that its steady-state gain is
// positive (a nose-up command gives a nose-up response whatever the effector sign convention,
// e.g. MH1000 elevon-down-positive).
StateSpace LoopCommandResponse(const LoopPoint& point, const std::string& who) {
  return clearance::CommandResponse(RequireLoop(point, who), point.command_input, point.response_output);
}

class BandwidthCriterion final : public Base {
 public:
  BandwidthCriterion(std::string name, double bw_lo, double bw_hi, double tau_lo, double tau_hi)
      : Base(std::move(name)), bw_lo_(bw_lo), bw_hi_(bw_hi), tau_lo_(tau_lo), tau_hi_(tau_hi) {}
  std::string type() const override { return "bandwidth"; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return true; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const StateSpace g = LoopCommandResponse(point, name());
    if (!IsStable(g.a)) return {false, -1.0};
    const PitchBandwidth bw = ComputePitchBandwidth(g, CriterionGrid());
    double margin = WindowMargin(bw.bandwidth_rad_s, bw_lo_, bw_hi_);
    // No -180 deg crossing: the phase delay is not measurable and counts as 0 s (as in seed 000's RPRA).
    const double tau = std::isfinite(bw.phase_delay_s) ? bw.phase_delay_s : 0.0;
    margin = std::min(margin, WindowMargin(tau, tau_lo_, tau_hi_));
    return {margin >= 0.0, margin};
  }

 private:
  double bw_lo_, bw_hi_, tau_lo_, tau_hi_;
};

class WeightedSensitivityCriterion final : public Base {
 public:
  WeightedSensitivityCriterion(std::string name, std::string set, StateSpace weight)
      : Base(std::move(name)), set_(std::move(set)), weight_(std::move(weight)) {}
  std::string type() const override { return "weighted_sensitivity"; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return true; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const models::ClosedLoop& loop = RequireLoop(point, name());
    if (point.error_output.empty())
      throw std::invalid_argument("criterion '" + name() + "': the closed loop has no tracking-error output");
    const int in = loop.system.InputIndex(point.command_input);
    const int out = loop.system.OutputIndex(point.error_output);
    const StateSpace s = SelectChannels(loop.system, {in}, {out});
    if (!IsStable(s.a)) return {false, -1.0};
    StateSpace w = weight_;
    if (!set_.empty()) {
      if (!point.weight) throw std::invalid_argument("criterion '" + name() + "': the model has no weight sets");
      w = point.weight(set_);
    }
    const HinfResult h = HinfNorm(Series(s, w));
    return {h.value <= 1.0, 1.0 - h.value};
  }

 private:
  std::string set_;
  StateSpace weight_;
};

class StepResponseCriterion final : public Base {
 public:
  StepResponseCriterion(std::string name, StepSpec spec) : Base(std::move(name)), spec_(std::move(spec)) {}
  std::string type() const override { return "step_response"; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return true; }
  bool time_domain() const override { return true; }
  bool judges(ManoeuvreKind k) const override { return k == ManoeuvreKind::kPitchStep; }
  double step_amplitude_rad() const override { return spec_.amplitude_rad; }
  double duration_s() const override { return spec_.duration_s; }
  CriterionVerdict Evaluate(const LoopPoint& point) const override {
    const models::ClosedLoop& loop = RequireLoop(point, name());
    if (!IsStable(loop.system.a)) return {false, -1.0};
    return EvaluateTrace(SimulateStep(loop, point.command_input, point.response_output,
                                      spec_.amplitude_rad, spec_.duration_s, spec_.dt_s));
  }
  CriterionVerdict EvaluateManoeuvre(const ResponseTrace& trace, const ManoeuvreSpec& m, const StateSpace* model,
                                     std::string* metrics_json) const override {
    const CriterionVerdict v = Criterion::EvaluateManoeuvre(trace, m, model, nullptr);
    if (metrics_json != nullptr) {
      const StepMetrics s = ComputeStepMetrics(trace, spec_);
      JsonWriter w;
      w.BeginObject().Key("overshoot_pct").Number(s.overshoot_pct).Key("rise_time_s").Number(s.rise_time_s);
      w.Key("settling_time_s").Number(s.settling_time_s).Key("steady_state_error").Number(s.steady_state_error);
      if (!spec_.envelope.empty()) w.Key("envelope_margin").Number(s.envelope_margin);
      w.EndObject();
      *metrics_json = w.str();
    }
    return v;
  }
  CriterionVerdict EvaluateTrace(const ResponseTrace& trace) const override {
    const StepMetrics m = ComputeStepMetrics(trace, spec_);
    double margin = kInf;
    auto upper = [&](double value, double limit) {  // value <= limit required
      if (std::isnan(limit)) return;
      if (!std::isfinite(value)) { margin = std::min(margin, -1.0); return; }
      margin = std::min(margin, limit > 0 ? (limit - value) / limit : limit - value);
    };
    upper(m.overshoot_pct, spec_.overshoot_pct);
    upper(m.rise_time_s, spec_.rise_time_s);
    upper(m.settling_time_s, spec_.settling_time_s);
    upper(m.steady_state_error, spec_.steady_state_error);
    if (!spec_.envelope.empty()) margin = std::min(margin, m.envelope_margin);
    if (!std::isfinite(margin)) margin = 1.0;
    return {margin >= 0.0, margin};
  }

 private:
  StepSpec spec_;
};

std::string RequireName(const YamlView& entry) {
  const std::string name = entry.String("name");
  if (name.empty() || name.size() > 64 ||
      !std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }))
    throw entry.Get("name").Error("a criterion name is 1-64 characters of [A-Za-z0-9_-]");
  return name;
}

}  // namespace

const std::vector<std::string>& CriterionTypes() {
  static const std::vector<std::string> kTypes = {"d_region", "modal", "margins", "bandwidth",
                                                  "weighted_sensitivity", "step_response",
                                                  "doublet_response", "frequency_response"};
  return kTypes;
}

geometry::DRegion ParseDRegion(const YamlView& node) {
  auto primitive = [](const YamlView& p) {
    if (!p.IsMap() || p.Keys().size() != 1)
      throw p.Error("expected one of {half_plane: {sigma}}, {sector: {zeta_min}}, {disk: {radius[, centre]}}, {band: {wn: [lo, hi]}}");
    const std::string kind = p.Keys().front();
    const YamlView v = p.Get(kind);
    geometry::DRegion r;
    if (kind == "half_plane") {
      r = geometry::DRegion::HalfPlane(v.Double("sigma", 0.0));
    } else if (kind == "sector") {
      const double z = v.Double("zeta_min");
      if (z < 0 || z >= 1) throw v.Get("zeta_min").Error("expected 0 <= zeta_min < 1");
      r = geometry::DRegion::Sector(z);
    } else if (kind == "disk") {
      const double radius = v.Double("radius");
      if (radius <= 0) throw v.Get("radius").Error("expected radius > 0");
      r = geometry::DRegion::Disk(radius, v.Double("centre", 0.0));
    } else if (kind == "band") {
      const auto wn = v.Range("wn");
      if (wn.first < 0) throw v.Get("wn").Error("expected 0 <= wn_min < wn_max");
      r = geometry::DRegion::Band(wn.first, wn.second);
    } else {
      const std::string close = ClosestMatch(kind, {"half_plane", "sector", "disk", "band"});
      throw p.Error("unknown D-region primitive '" + kind + "'" + (close.empty() ? "" : " (did you mean '" + close + "'?)"));
    }
    v.Finish();
    return r;
  };
  if (node.IsSequence()) {
    if (node.Size() == 0) throw node.Error("a D region needs at least one primitive");
    geometry::DRegion region = primitive(node.At(0));
    for (std::size_t i = 1; i < node.Size(); ++i) region = region.Intersect(primitive(node.At(i)));
    return region;
  }
  return primitive(node);
}

CriterionPtr MakeDRegionCriterion(std::string name, geometry::DRegion region) {
  return std::make_shared<DRegionCriterion>(std::move(name), std::move(region));
}
CriterionPtr MakeModalCriterion(std::string name, std::vector<ModeWindow> windows) {
  return std::make_shared<ModalCriterion>(std::move(name), std::move(windows));
}
CriterionPtr MakeMarginsCriterion(std::string name, double gm, double pm) {
  return std::make_shared<MarginsCriterion>(std::move(name), gm, pm);
}
CriterionPtr MakeBandwidthCriterion(std::string name, double bw_lo, double bw_hi, double tau_lo, double tau_hi) {
  return std::make_shared<BandwidthCriterion>(std::move(name), bw_lo, bw_hi, tau_lo, tau_hi);
}
CriterionPtr MakeWeightedSensitivityCriterion(std::string name, std::string set, StateSpace w) {
  return std::make_shared<WeightedSensitivityCriterion>(std::move(name), std::move(set), std::move(w));
}
CriterionPtr MakeStepResponseCriterion(std::string name, StepSpec spec) {
  return std::make_shared<StepResponseCriterion>(std::move(name), std::move(spec));
}

StepMetrics ComputeStepMetrics(const ResponseTrace& trace, const StepSpec& spec) {
  StepMetrics m;
  const std::size_t n = trace.response.size();
  if (n < 2 || trace.time_s.size() != n) return m;
  const double step = spec.amplitude_rad;
  const std::size_t tail = std::max<std::size_t>(1, n / 20);
  double final_value = 0;
  for (std::size_t k = n - tail; k < n; ++k) final_value += trace.response[k];
  final_value /= static_cast<double>(tail);
  double peak = -kInf;
  for (double y : trace.response) peak = std::max(peak, step >= 0 ? y : -y);
  const double fin = step >= 0 ? final_value : -final_value;
  const double amp = std::abs(step);
  m.overshoot_pct = std::max(0.0, (peak - fin) / amp * 100.0);
  m.steady_state_error = amp > 0 ? std::abs(1.0 - fin / amp) : 0.0;
  // 10-90 % rise time relative to the final value, linear interpolation between samples.
  auto crossing = [&](double level) {
    for (std::size_t k = 1; k < n; ++k) {
      const double y0 = (step >= 0 ? 1 : -1) * trace.response[k - 1];
      const double y1 = (step >= 0 ? 1 : -1) * trace.response[k];
      if (y0 < level && y1 >= level)
        return trace.time_s[k - 1] + (level - y0) / (y1 - y0) * (trace.time_s[k] - trace.time_s[k - 1]);
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  if (fin > 0) m.rise_time_s = crossing(0.9 * fin) - crossing(0.1 * fin);
  const double band = spec.settling_band_pct / 100.0 * amp;
  m.settling_time_s = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    if (std::abs(trace.response[k] - step) > band) {
      m.settling_time_s = k + 1 < n ? trace.time_s[k + 1] : std::numeric_limits<double>::quiet_NaN();
      break;
    }
  }
  if (!spec.envelope.empty()) {
    const auto& env = spec.envelope;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = trace.time_s[k];
      if (t < env.front()[0] || t > env.back()[0]) continue;
      std::size_t j = 1;
      while (j < env.size() && env[j][0] < t) ++j;
      j = std::min(j, env.size() - 1);
      const double t0 = env[j - 1][0], t1 = env[j][0];
      const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
      const double lo = env[j - 1][1] + f * (env[j][1] - env[j - 1][1]);
      const double hi = env[j - 1][2] + f * (env[j][2] - env[j - 1][2]);
      const double y = amp > 0 ? trace.response[k] / step : 0.0;
      m.envelope_margin = std::min(m.envelope_margin, std::min(y - lo, hi - y));
    }
  }
  return m;
}

CriterionPtr ParseCriterion(const YamlView& entry) {
  if (!entry.IsMap()) throw entry.Error("expected a criterion map with 'name' and 'type'");
  const std::string name = RequireName(entry);
  const std::string type = entry.Get("type").AsEnum(CriterionTypes());
  CriterionPtr c;
  if (type == "d_region") {
    c = MakeDRegionCriterion(name, ParseDRegion(entry.Get("region")));
  } else if (type == "modal") {
    std::vector<ModeWindow> windows;
    for (const char* mode : {"short_period", "phugoid"}) {
      auto w = entry.Find(mode);
      if (!w) continue;
      ModeWindow mw;
      mw.mode = mode;
      if (w->Has("wn")) {
        std::tie(mw.wn_min_rad_s, mw.wn_max_rad_s) = w->Range("wn");
        mw.has_wn = true;
      }
      if (w->Has("zeta")) {
        std::tie(mw.zeta_min, mw.zeta_max) = w->Range("zeta");
        mw.has_zeta = true;
      }
      if (!mw.has_wn && !mw.has_zeta) throw w->Error("expected 'wn: [lo, hi]' and/or 'zeta: [lo, hi]'");
      w->Finish();
      windows.push_back(mw);
    }
    if (windows.empty()) throw entry.Error("a modal criterion needs 'short_period' and/or 'phugoid'");
    c = MakeModalCriterion(name, windows);
  } else if (type == "margins") {
    const double gm = entry.Double("gain_margin_db", 6.0);
    const double pm = entry.Double("phase_margin_deg", 45.0);
    if (gm < 0) throw entry.Get("gain_margin_db").Error("expected >= 0 dB");
    if (pm < 0 || pm >= 180) throw entry.Get("phase_margin_deg").Error("expected 0 <= PM < 180 deg");
    c = MakeMarginsCriterion(name, gm, pm);
  } else if (type == "bandwidth") {
    const auto bw = entry.Range("bandwidth_rad_s");
    const auto tau = entry.Has("phase_delay_s") ? entry.Range("phase_delay_s", true) : std::pair<double, double>{0.0, 1e9};
    c = MakeBandwidthCriterion(name, bw.first, bw.second, tau.first, tau.second);
  } else if (type == "weighted_sensitivity") {
    std::string set;
    StateSpace w;
    if (auto ws = entry.Find("weights")) {
      set = ws->AsString();
    } else {
      const YamlView wv = entry.Get("weight");
      const double k = wv.Double("k_hf"), z = wv.Double("z"), p = wv.Double("p");
      if (p <= 0) throw wv.Get("p").Error("the weight pole must be > 0 (stable weight)");
      w.a = Eigen::MatrixXd::Constant(1, 1, -p);
      w.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
      w.c = Eigen::MatrixXd::Constant(1, 1, k * (z - p));
      w.d = Eigen::MatrixXd::Constant(1, 1, k);
      w.Validate();
      wv.Finish();
    }
    c = MakeWeightedSensitivityCriterion(name, set, w);
  } else if (type == "doublet_response" || type == "frequency_response") {
    c = ParseManoeuvreCriterion(name, type, entry);
  } else {  // step_response
    StepSpec s;
    s.amplitude_rad = entry.Double("amplitude_rad", s.amplitude_rad);
    if (s.amplitude_rad == 0) throw entry.Get("amplitude_rad").Error("the step amplitude must not be 0");
    s.duration_s = entry.Double("duration_s", s.duration_s);
    s.dt_s = entry.Double("dt_s", s.dt_s);
    if (s.duration_s <= 0 || s.duration_s > 600) throw entry.Error("duration_s must be in (0, 600]");
    if (s.dt_s <= 0 || s.duration_s / s.dt_s > 1e6) throw entry.Error("dt_s must be > 0 and give at most 1e6 samples");
    s.overshoot_pct = entry.Double("overshoot_pct", NAN);
    s.rise_time_s = entry.Double("rise_time_s", NAN);
    s.settling_time_s = entry.Double("settling_time_s", NAN);
    s.settling_band_pct = entry.Double("settling_band_pct", s.settling_band_pct);
    s.steady_state_error = entry.Double("steady_state_error", NAN);
    if (auto env = entry.Find("envelope")) {
      for (std::size_t i = 0; i < env->Size(); ++i) {
        const auto row = env->At(i).AsDoubles();
        if (row.size() != 3 || row[1] > row[2]) throw env->At(i).Error("expected [t_s, lo, hi] with lo <= hi");
        if (i > 0 && row[0] <= s.envelope.back()[0]) throw env->At(i).Error("envelope times must increase");
        s.envelope.push_back({row[0], row[1], row[2]});
      }
    }
    if (std::isnan(s.overshoot_pct) && std::isnan(s.rise_time_s) && std::isnan(s.settling_time_s) &&
        std::isnan(s.steady_state_error) && s.envelope.empty())
      throw entry.Error("a step_response criterion needs at least one requirement");
    c = MakeStepResponseCriterion(name, s);
  }
  entry.Finish();
  return c;
}

}  // namespace clearance
