#include "clearance/criteria/manoeuvre_criteria.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "clearance/criteria/frequency_estimate.h"
#include "clearance/lti/freq_response.h"
#include "clearance/lti/modal.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Upper-bound requirement value <= limit folded into the margin (fraction of the limit).
void Upper(double value, double limit, double* margin) {
  if (std::isnan(limit)) return;
  if (!std::isfinite(value)) {
    *margin = std::min(*margin, -1.0);
    return;
  }
  *margin = std::min(*margin, limit > 0 ? (limit - value) / limit : limit - value);
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

CriterionVerdict Finish(double margin) {
  if (!std::isfinite(margin)) margin = margin > 0 ? 1.0 : -1.0;
  return {margin >= 0.0, margin};
}

// Shared: the model side flies the manoeuvre on the linear loop at the criterion's dt.
class ManoeuvreCriterion : public Criterion {
 public:
  ManoeuvreCriterion(std::string name, ManoeuvreKind kind, double dt_s) : name_(std::move(name)), kind_(kind), dt_s_(dt_s) {}
  const std::string& name() const override { return name_; }
  std::string margin_unit() const override { return "-"; }
  bool needs_loop() const override { return true; }
  bool judges(ManoeuvreKind k) const override { return k == kind_; }
  bool manoeuvre_only() const override { return true; }
  CriterionVerdict Evaluate(const LoopPoint&) const override {
    throw std::logic_error("criterion '" + name_ + "' (" + type() + ") is judged on a hil stage's " + ToString(kind_) + "s only");
  }
  CriterionVerdict EvaluateManoeuvreOnModel(const LoopPoint& point, const ManoeuvreSpec& m, std::string* metrics_json) const override {
    if (!judges(m.kind)) return Criterion::EvaluateManoeuvreOnModel(point, m, metrics_json);
    if (point.loop == nullptr) throw std::logic_error("criterion '" + name_ + "' needs the closed loop");
    if (metrics_json != nullptr) *metrics_json = "{}";
    const StateSpace g = CommandResponse(*point.loop, point.command_input, point.response_output);
    if (!IsStable(g.a)) return {false, -1.0};
    return EvaluateManoeuvre(SimulateManoeuvre(g, m, m.record_s(), dt_s_), m, &g, metrics_json);
  }

 protected:
  void Check(const ManoeuvreSpec& m) const {
    if (!judges(m.kind)) throw std::logic_error("criterion '" + name_ + "' (" + type() + ") does not judge a " + ToString(m.kind));
  }

 private:
  std::string name_;
  ManoeuvreKind kind_;
  double dt_s_;
};

class DoubletCriterion final : public ManoeuvreCriterion {
 public:
  DoubletCriterion(std::string name, DoubletSpec spec)
      : ManoeuvreCriterion(std::move(name), ManoeuvreKind::kDoublet, spec.dt_s), spec_(spec) {}
  std::string type() const override { return "doublet_response"; }
  std::string CheckManoeuvre(const ManoeuvreSpec& m) const override {
    if (judges(m.kind) && spec_.return_time_s > m.tail_s)
      return "criterion '" + name() + "' wants return_time_s " + Num(spec_.return_time_s) +
             " s, longer than the doublet's tail_s " + Num(m.tail_s) + " s (the record ends first)";
    return "";
  }
  CriterionVerdict EvaluateManoeuvre(const ResponseTrace& trace, const ManoeuvreSpec& m, const StateSpace*,
                                     std::string* metrics_json) const override {
    Check(m);
    const DoubletMetrics d = ComputeDoubletMetrics(trace, m, spec_);
    if (metrics_json != nullptr) {
      JsonWriter w;
      w.BeginObject().Key("return_time_s").Number(d.return_time_s).Key("peak_pct").Number(d.peak_pct).EndObject();
      *metrics_json = w.str();
    }
    double margin = kInf;
    Upper(d.return_time_s, spec_.return_time_s, &margin);
    Upper(d.peak_pct, spec_.peak_pct, &margin);
    return Finish(margin);
  }

 private:
  DoubletSpec spec_;
};

class FrequencyResponseCriterion final : public ManoeuvreCriterion {
 public:
  FrequencyResponseCriterion(std::string name, FrequencyResponseSpec spec)
      : ManoeuvreCriterion(std::move(name), ManoeuvreKind::kSweep, spec.dt_s), spec_(std::move(spec)) {}
  std::string type() const override { return "frequency_response"; }
  std::string CheckManoeuvre(const ManoeuvreSpec& m) const override {
    if (!judges(m.kind)) return "";
    for (double f : AnalysisFrequencies(spec_, m))
      if (f <= m.f0_hz || f >= m.f1_hz)
        return "criterion '" + name() + "' analyses " + Num(f) + " Hz, outside the sweep band (" +
               Num(m.f0_hz) + ", " + Num(m.f1_hz) + ") Hz";
    return "";
  }
  CriterionVerdict EvaluateManoeuvre(const ResponseTrace& trace, const ManoeuvreSpec& m, const StateSpace* model,
                                     std::string* metrics_json) const override {
    Check(m);
    const bool compares = !std::isnan(spec_.gain_error_db) || !std::isnan(spec_.phase_error_deg);
    if (compares && model == nullptr)
      throw std::logic_error("criterion '" + name() + "' compares with the linear model, and none was given");
    const FrequencyResponseMetrics f = ComputeFrequencyResponseMetrics(trace, m, spec_, model);
    if (metrics_json != nullptr) {
      JsonWriter w;
      w.BeginObject().Key("gain_error_db").Number(f.gain_error_db).Key("phase_error_deg").Number(f.phase_error_deg);
      w.Key("peak_db").Number(f.peak_db).Key("points").BeginArray();
      for (const FrequencyPoint& p : f.points) {
        w.BeginObject().Key("frequency_hz").Number(p.frequency_hz).Key("gain_db").Number(p.gain_db);
        w.Key("phase_deg").Number(p.phase_deg).Key("model_gain_db").Number(p.model_gain_db);
        w.Key("model_phase_deg").Number(p.model_phase_deg).EndObject();
      }
      w.EndArray().EndObject();
      *metrics_json = w.str();
    }
    double margin = kInf;
    Upper(f.gain_error_db, spec_.gain_error_db, &margin);
    Upper(f.phase_error_deg, spec_.phase_error_deg, &margin);
    Upper(f.peak_db, spec_.peak_db, &margin);
    return Finish(margin);
  }

 private:
  FrequencyResponseSpec spec_;
};

}  // namespace

DoubletMetrics ComputeDoubletMetrics(const ResponseTrace& trace, const ManoeuvreSpec& m, const DoubletSpec& spec) {
  DoubletMetrics d;
  const std::size_t n = trace.response.size();
  const double amp = std::abs(m.amplitude_rad);
  if (n < 2 || trace.time_s.size() != n || !(amp > 0.0)) return d;
  double peak = 0.0;
  for (double y : trace.response) peak = std::max(peak, std::abs(y));
  d.peak_pct = std::isfinite(peak) ? peak / amp * 100.0 : kNaN;
  // Return: the last sample outside the band after the doublet ends; the time it re-enters,
  // interpolated between that sample and the next (NaN when the record ends outside the band).
  const double t_end = m.input_s(), band = spec.return_band_pct / 100.0 * amp;
  d.return_time_s = 0.0;
  for (std::size_t k = n; k-- > 0;) {
    if (trace.time_s[k] < t_end) break;
    const double y = std::abs(trace.response[k]);
    if (!std::isfinite(y)) {
      d.return_time_s = kNaN;
      break;
    }
    if (y > band) {
      if (k + 1 >= n) {
        d.return_time_s = kNaN;
        break;
      }
      const double y1 = std::abs(trace.response[k + 1]);
      const double f = y > y1 ? (y - band) / (y - y1) : 1.0;
      d.return_time_s = trace.time_s[k] + f * (trace.time_s[k + 1] - trace.time_s[k]) - t_end;
      break;
    }
  }
  return d;
}

std::vector<double> AnalysisFrequencies(const FrequencyResponseSpec& spec, const ManoeuvreSpec& m) {
  return spec.frequencies_hz.empty() ? SweepAnalysisFrequencies(m.f0_hz, m.f1_hz, spec.points) : spec.frequencies_hz;
}

FrequencyResponseMetrics ComputeFrequencyResponseMetrics(const ResponseTrace& trace, const ManoeuvreSpec& m,
                                                         const FrequencyResponseSpec& spec, const StateSpace* model) {
  FrequencyResponseMetrics out;
  const std::vector<double> freqs = AnalysisFrequencies(spec, m);
  const auto est = EstimateFrequencyResponse(trace, freqs);
  double peak = -kInf, gain_err = 0.0, phase_err = 0.0;
  for (std::size_t i = 0; i < freqs.size(); ++i) {
    FrequencyPoint p;
    p.frequency_hz = freqs[i];
    p.gain_db = 20.0 * std::log10(std::abs(est[i]));
    p.phase_deg = std::arg(est[i]) * 180.0 / M_PI;
    peak = std::max(peak, std::isfinite(p.gain_db) ? p.gain_db : kInf);
    if (model != nullptr) {
      const std::complex<double> t = FreqResponse(*model, std::complex<double>(0.0, 2.0 * M_PI * freqs[i]))(0, 0);
      p.model_gain_db = 20.0 * std::log10(std::abs(t));
      p.model_phase_deg = std::arg(t) * 180.0 / M_PI;
      const double dg = std::abs(p.gain_db - p.model_gain_db);
      const double dp = std::abs(std::remainder(p.phase_deg - p.model_phase_deg, 360.0));
      gain_err = std::max(gain_err, std::isfinite(dg) ? dg : kInf);
      phase_err = std::max(phase_err, std::isfinite(dp) ? dp : kInf);
    }
    out.points.push_back(p);
  }
  out.peak_db = std::isfinite(peak) ? peak : kNaN;
  if (model != nullptr) {
    out.gain_error_db = std::isfinite(gain_err) ? gain_err : kNaN;
    out.phase_error_deg = std::isfinite(phase_err) ? phase_err : kNaN;
  }
  return out;
}

CriterionPtr MakeDoubletCriterion(std::string name, DoubletSpec spec) {
  return std::make_shared<DoubletCriterion>(std::move(name), spec);
}
CriterionPtr MakeFrequencyResponseCriterion(std::string name, FrequencyResponseSpec spec) {
  return std::make_shared<FrequencyResponseCriterion>(std::move(name), std::move(spec));
}

CriterionPtr ParseManoeuvreCriterion(const std::string& name, const std::string& type, const YamlView& entry) {
  auto dt = [&](double fallback) {
    const double v = entry.Double("dt_s", fallback);
    if (!(v > 0.0 && v <= 0.1)) throw entry.Get("dt_s").Error("expected 0 < dt_s <= 0.1");
    return v;
  };
  auto positive = [&](const char* key) {
    const double v = entry.Double(key, kNaN);
    if (!std::isnan(v) && !(v > 0.0)) throw entry.Get(key).Error(std::string("expected ") + key + " > 0");
    return v;
  };
  if (type == "doublet_response") {
    DoubletSpec s;
    s.return_band_pct = entry.Double("return_band_pct", s.return_band_pct);
    if (!(s.return_band_pct > 0.0 && s.return_band_pct < 100.0)) throw entry.Get("return_band_pct").Error("expected 0 < return_band_pct < 100");
    s.return_time_s = positive("return_time_s");
    s.peak_pct = positive("peak_pct");
    s.dt_s = dt(s.dt_s);
    if (std::isnan(s.return_time_s) && std::isnan(s.peak_pct))
      throw entry.Error("a doublet_response criterion needs return_time_s and/or peak_pct");
    return MakeDoubletCriterion(name, s);
  }
  FrequencyResponseSpec s;
  if (auto f = entry.Find("frequencies_hz")) {
    s.frequencies_hz = f->AsDoubles();
    if (s.frequencies_hz.empty() || s.frequencies_hz.size() > 64) throw f->Error("expected 1 to 64 frequencies");
    for (std::size_t i = 0; i < s.frequencies_hz.size(); ++i)
      if (!(s.frequencies_hz[i] > 0.0)) throw f->At(i).Error("expected a frequency > 0 Hz");
  }
  s.points = static_cast<int>(entry.Int("points", s.points, 1, 64));
  s.gain_error_db = positive("gain_error_db");
  s.phase_error_deg = positive("phase_error_deg");
  s.peak_db = entry.Double("peak_db", kNaN);
  s.dt_s = dt(s.dt_s);
  if (std::isnan(s.gain_error_db) && std::isnan(s.phase_error_deg) && std::isnan(s.peak_db))
    throw entry.Error("a frequency_response criterion needs gain_error_db, phase_error_deg and/or peak_db");
  return MakeFrequencyResponseCriterion(name, std::move(s));
}

}  // namespace clearance
