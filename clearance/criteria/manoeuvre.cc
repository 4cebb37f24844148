#include "clearance/criteria/manoeuvre.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "clearance/util/json_writer.h"

namespace clearance {
namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kRadPerDeg = kTwoPi / 360.0;
}  // namespace

const char* ToString(ManoeuvreKind k) {
  switch (k) {
    case ManoeuvreKind::kPitchStep: return "pitch_step";
    case ManoeuvreKind::kDoublet: return "doublet";
    case ManoeuvreKind::kSweep: return "sweep";
  }
  return "pitch_step";
}

double ManoeuvreSpec::input_s() const {
  switch (kind) {
    case ManoeuvreKind::kPitchStep: return 0.0;
    case ManoeuvreKind::kDoublet: return 2.0 * half_period_s;
    case ManoeuvreKind::kSweep: return duration_s;
  }
  return 0.0;
}

double ManoeuvreCommand(const ManoeuvreSpec& m, double tau) noexcept {
  if (tau < 0.0) return 0.0;
  switch (m.kind) {
    case ManoeuvreKind::kPitchStep:
      return m.amplitude_rad;
    case ManoeuvreKind::kDoublet:
      if (tau < m.half_period_s) return m.amplitude_rad;
      if (tau < 2.0 * m.half_period_s) return -m.amplitude_rad;
      return 0.0;
    case ManoeuvreKind::kSweep:
      if (tau > m.duration_s) return 0.0;
      return m.amplitude_rad * std::sin(kTwoPi * (m.f0_hz * tau + (m.f1_hz - m.f0_hz) * tau * tau / (2.0 * m.duration_s)));
  }
  return 0.0;
}

ManoeuvreSpec ParseManoeuvre(const YamlView& entry) {
  ManoeuvreSpec m;
  const char* kForms = "expected pitch_step, {doublet: {amplitude_deg, half_period_s}} or {sweep: {amplitude_deg, f0_hz, f1_hz, duration_s}}";
  if (entry.IsScalar()) {
    entry.AsEnum({"pitch_step"});
    return m;
  }
  if (!entry.IsMap() || entry.Keys().size() != 1) throw entry.Error(kForms);
  const std::string kind = entry.Keys().front();
  const YamlView v = entry.Get(kind);
  if (kind != "doublet" && kind != "sweep") {
    const std::string close = ClosestMatch(kind, {"doublet", "sweep", "pitch_step"});
    throw entry.Error("unknown manoeuvre '" + kind + "'" + (close.empty() ? "" : " (did you mean '" + close + "'?)") + "; " + kForms);
  }
  if (!v.IsMap()) throw v.Error(kForms);
  // Unknown keys first, so a misspelt required key is named as such (not as missing).
  const std::vector<std::string> allowed = kind == "doublet" ? std::vector<std::string>{"amplitude_deg", "half_period_s", "tail_s"}
                                                             : std::vector<std::string>{"amplitude_deg", "f0_hz", "f1_hz", "duration_s", "tail_s"};
  for (const std::string& key : v.Keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string close = ClosestMatch(key, allowed);
    throw v.Get(key).Error("unknown key '" + key + "' in a " + kind + (close.empty() ? "" : " (did you mean '" + close + "'?)"));
  }
  const double amp_deg = v.Double("amplitude_deg");
  if (!(amp_deg != 0.0 && std::abs(amp_deg) <= 30.0)) throw v.Get("amplitude_deg").Error("expected 0 < |amplitude_deg| <= 30");
  m.amplitude_rad = amp_deg * kRadPerDeg;
  if (kind == "doublet") {
    m.kind = ManoeuvreKind::kDoublet;
    m.half_period_s = v.Double("half_period_s");
    if (!(m.half_period_s >= 0.05 && m.half_period_s <= 60.0)) throw v.Get("half_period_s").Error("expected 0.05 <= half_period_s <= 60");
    m.tail_s = v.Double("tail_s", 10.0);
  } else {
    m.kind = ManoeuvreKind::kSweep;
    m.f0_hz = v.Double("f0_hz");
    m.f1_hz = v.Double("f1_hz");
    m.duration_s = v.Double("duration_s");
    if (!(m.f0_hz > 0.0)) throw v.Get("f0_hz").Error("expected f0_hz > 0");
    if (!(m.f1_hz > m.f0_hz && m.f1_hz <= 50.0)) throw v.Get("f1_hz").Error("expected f0_hz < f1_hz <= 50");
    if (!(m.duration_s >= 1.0 && m.duration_s <= 600.0)) throw v.Get("duration_s").Error("expected 1 <= duration_s <= 600");
    if (m.duration_s * m.f0_hz < 1.0) throw v.Get("duration_s").Error("expected duration_s * f0_hz >= 1 (at least one cycle at f0)");
    m.tail_s = v.Double("tail_s", 5.0);
  }
  if (!(m.tail_s >= 0.0 && m.tail_s <= 600.0)) throw v.Get("tail_s").Error("expected 0 <= tail_s <= 600");
  v.Finish();
  return m;
}

std::string ManoeuvreJson(const ManoeuvreSpec& m) {
  JsonWriter w;
  w.BeginObject().Key("kind").String(ToString(m.kind)).Key("amplitude_rad").Number(m.amplitude_rad);
  if (m.kind == ManoeuvreKind::kDoublet) w.Key("half_period_s").Number(m.half_period_s);
  if (m.kind == ManoeuvreKind::kSweep)
    w.Key("f0_hz").Number(m.f0_hz).Key("f1_hz").Number(m.f1_hz).Key("duration_s").Number(m.duration_s);
  if (m.kind != ManoeuvreKind::kPitchStep) w.Key("tail_s").Number(m.tail_s);
  w.Key("record_s").Number(m.record_s()).EndObject();
  return w.str();
}

}  // namespace clearance
