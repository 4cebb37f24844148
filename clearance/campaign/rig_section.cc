#include "clearance/campaign/rig_section.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

namespace clearance {

namespace {

const std::vector<std::string>& FaultNames() {
  static const std::vector<std::string> kNames = {"sensor_freeze", "sensor_dropout", "sensor_bias_step",
                                                  "actuator_stuck", "actuator_loss", "frame_drop", "frame_delay",
                                                  "sensor_nonfinite"};
  return kNames;
}

RigMode ParseMode(const YamlView& v) {
  const std::string mode = v.AsEnum({"local", "attach", "inprocess"});
  return mode == "attach" ? RigMode::kAttach : mode == "inprocess" ? RigMode::kInProcess : RigMode::kLocal;
}

// A path of the campaign file: relative ones are taken from the campaign file's directory.
std::string CampaignPath(const YamlView& v) {
  const std::string p = v.AsString();
  if (p.empty()) throw v.Error("expected a path");
  const std::filesystem::path path(p);
  if (path.is_absolute()) return p;
  return (std::filesystem::path(v.file()).parent_path() / path).lexically_normal().string();
}

bool ValidStationName(const std::string& n) {
  if (n.empty() || n.size() > 40) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
  });
}

// `rig.stations`: a non-empty list of maps {name, mode, domain, profile, security}.
std::vector<RigStationSetting> ParseStations(const YamlView& list, const RigSection& s) {
  if (!list.IsSequence() || list.Size() == 0)
    throw list.Error("expected a non-empty list of stations: {name, mode, domain, profile, security}");
  std::vector<RigStationSetting> out;
  std::set<std::string> names;
  std::set<int> domains;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const YamlView e = list.At(i);
    if (!e.IsMap()) throw e.Error("expected a station: {name: bench-a, domain: 41}");
    RigStationSetting st;
    st.node = e;
    st.name = e.String("name");
    if (!ValidStationName(st.name))
      throw e.Get("name").Error("a station name is 1 to 40 letters, digits, '.', '_' or '-'");
    if (!names.insert(st.name).second) throw e.Get("name").Error("station '" + st.name + "' is named twice");
    if (e.Has("mode")) st.mode = ParseMode(e.Get("mode"));
    const RigMode mode = st.mode.value_or(s.mode);
    if (mode == RigMode::kInProcess && s.step == RigStepMode::kRealtime)
      throw e.Get("mode").Error("mode inprocess flies lockstep only (real time needs the rig's nodes: mode local or attach)");
    if (mode == RigMode::kInProcess && s.security_required)
      throw e.Get("mode").Error("mode inprocess has no DDS to secure, and the rig says security: required");
    st.domain = static_cast<int>(e.Int("domain", -1, 0, 232));
    if (mode == RigMode::kAttach && st.domain < 0) st.domain = 0;
    if (st.domain >= 0 && mode != RigMode::kInProcess && !domains.insert(st.domain).second)
      throw (e.Has("domain") ? e.Get("domain") : e).Error("DDS domain " + std::to_string(st.domain) +
                                                          " is another station's: every station needs a domain of its own");
    if (e.Has("profile")) st.profile = CampaignPath(e.Get("profile"));
    if (e.Has("security")) st.security = CampaignPath(e.Get("security"));
    if (mode == RigMode::kInProcess && (!st.profile.empty() || !st.security.empty()))
      throw e.Get(st.profile.empty() ? "security" : "profile").Error("mode inprocess has no DDS (profile and security need mode local or attach)");
    e.Finish();
    out.push_back(std::move(st));
  }
  return out;
}

}  // namespace

RigSection RigSection::ForStation(std::size_t i) const {
  RigSection r = *this;
  const RigStationSetting& st = stations.at(i);
  if (st.mode) r.mode = *st.mode;
  r.domain = st.domain;
  r.stations.clear();
  return r;
}

const char* RigFaultKindName(RigFaultKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i >= 1 && i <= FaultNames().size() ? FaultNames()[i - 1].c_str() : "none";
}

bool IsSensorFault(RigFaultKind k) {
  return k == RigFaultKind::kSensorFreeze || k == RigFaultKind::kSensorDropout || k == RigFaultKind::kSensorBiasStep ||
         k == RigFaultKind::kSensorNonfinite;
}

bool IsActuatorFault(RigFaultKind k) { return k == RigFaultKind::kActuatorStuck || k == RigFaultKind::kActuatorLoss; }

RigSection ParseRigSection(const YamlView& rig) {
  RigSection s;
  if (!rig.node().IsDefined() || rig.node().IsNull()) return s;
  if (!rig.IsMap()) throw rig.Error("expected a map of rig settings (see docs/campaign.md)");
  s.node = rig;
  if (rig.Has("mode")) s.mode = ParseMode(rig.Get("mode"));
  s.domain = static_cast<int>(rig.Int("domain", -1, 0, 232));
  s.step = rig.Has("step") && rig.Get("step").AsEnum({"lockstep", "realtime"}) == "realtime" ? RigStepMode::kRealtime
                                                                                             : RigStepMode::kLockstep;
  if (s.mode == RigMode::kInProcess && s.step == RigStepMode::kRealtime)
    throw rig.Get("step").Error("mode inprocess flies lockstep only (real time needs the rig's nodes: mode local or attach)");
  s.plant_rate_hz = rig.Double("plant_rate_hz", 1000.0);
  if (!(s.plant_rate_hz >= 10.0 && s.plant_rate_hz <= 20000.0)) throw rig.Get("plant_rate_hz").Error("expected 10 <= plant_rate_hz <= 20000");
  s.frame_divider = static_cast<int>(rig.Int("frame_divider", 1, 1, 1000));
  s.start_s = rig.Double("start_s", 0.5);
  if (!(s.start_s >= 0.0 && s.start_s <= 60.0)) throw rig.Get("start_s").Error("expected 0 <= start_s <= 60");
  s.duration_s = rig.Double("duration_s", 0.0);
  if (!(s.duration_s >= 0.0 && s.duration_s <= 3600.0)) throw rig.Get("duration_s").Error("expected 0 <= duration_s <= 3600 (0: longest criterion)");
  s.noise_seed = static_cast<std::uint64_t>(rig.Int("noise_seed", 1, 0, std::numeric_limits<long long>::max()));
  s.trace_samples = static_cast<int>(rig.Int("trace_samples", 400, 10, 20000));
  s.node_timeout_s = rig.Double("node_timeout_s", 15.0);
  if (!(s.node_timeout_s > 0.0 && s.node_timeout_s <= 600.0)) throw rig.Get("node_timeout_s").Error("expected 0 < node_timeout_s <= 600");
  s.progress_timeout_s = rig.Double("progress_timeout_s", 5.0);
  if (!(s.progress_timeout_s > 0.0 && s.progress_timeout_s <= 600.0)) throw rig.Get("progress_timeout_s").Error("expected 0 < progress_timeout_s <= 600");
  s.realtime_priority = rig.Bool("realtime_priority", false);
  if (rig.Has("security")) {
    s.security_required = rig.Get("security").AsEnum({"required", "optional"}) == "required";
    if (s.security_required && s.mode == RigMode::kInProcess)
      throw rig.Get("security").Error("mode inprocess has no DDS to secure (security: required needs mode local or attach)");
  }
  if (auto sensors = rig.Find("sensors")) {
    if (!sensors->IsMap()) throw sensors->Error("expected a map: plant output name -> {noise_std, bias, quantum, delay_steps}");
    for (const std::string& ch : sensors->Keys()) {
      const YamlView v = sensors->Get(ch);
      RigSensorSetting m;
      m.noise_std = v.Double("noise_std", 0.0);
      if (!(m.noise_std >= 0.0)) throw v.Get("noise_std").Error("expected noise_std >= 0");
      m.bias = v.Double("bias", 0.0);
      m.quantum = v.Double("quantum", 0.0);
      if (!(m.quantum >= 0.0)) throw v.Get("quantum").Error("expected quantum >= 0");
      m.delay_steps = static_cast<int>(v.Int("delay_steps", 0, 0, kRigMaxSensorDelay));
      v.Finish();
      s.sensors[ch] = m;
    }
  }
  if (auto acts = rig.Find("actuators")) {
    if (!acts->IsMap()) throw acts->Error("expected a map: plant input name -> {min_pct, max_pct, rate_limit}");
    for (const std::string& ch : acts->Keys()) {
      const YamlView v = acts->Get(ch);
      RigActuatorSetting m;
      m.min_pct = v.Double("min_pct", -100.0);
      m.max_pct = v.Double("max_pct", 100.0);
      if (!(m.min_pct < m.max_pct)) throw v.Error("expected min_pct < max_pct");
      m.rate_limit = v.Double("rate_limit", 0.0);
      if (!(m.rate_limit >= 0.0)) throw v.Get("rate_limit").Error("expected rate_limit >= 0 (%/s; 0 = none)");
      v.Finish();
      s.actuators[ch] = m;
    }
  }
  if (auto faults = rig.Find("faults")) {
    if (!faults->IsSequence()) throw faults->Error("expected a list of faults");
    if (faults->Size() > static_cast<std::size_t>(kRigMaxFaults)) throw faults->Error("at most " + std::to_string(kRigMaxFaults) + " faults per run");
    for (std::size_t i = 0; i < faults->Size(); ++i) {
      const YamlView f = faults->At(i);
      RigFaultSetting fs;
      const std::string kind = f.Get("kind").AsEnum(FaultNames());
      fs.kind = static_cast<RigFaultKind>(std::find(FaultNames().begin(), FaultNames().end(), kind) - FaultNames().begin() + 1);
      if (IsSensorFault(fs.kind) || IsActuatorFault(fs.kind)) {
        fs.channel = f.String("channel");
        fs.channel_node = f.Get("channel");
      }
      fs.start_s = f.Double("start_s", 0.0);
      if (!(fs.start_s >= 0.0)) throw f.Get("start_s").Error("expected start_s >= 0");
      fs.end_s = f.Double("end_s", 0.0);
      if (fs.end_s != 0.0 && !(fs.end_s > fs.start_s)) throw f.Get("end_s").Error("expected end_s > start_s (or 0: never ends)");
      const bool needs_value = fs.kind == RigFaultKind::kSensorBiasStep || fs.kind == RigFaultKind::kActuatorLoss ||
                               fs.kind == RigFaultKind::kFrameDelay;
      fs.value = needs_value ? f.Double("value") : f.Double("value", 0.0);
      if (fs.kind == RigFaultKind::kActuatorLoss && !(fs.value >= 0.0 && fs.value <= 1.0))
        throw f.Get("value").Error("actuator_loss: expected an effectiveness factor in [0, 1]");
      if (fs.kind == RigFaultKind::kFrameDelay &&
          !(fs.value >= 1.0 && fs.value <= kRigMaxSensorDelay && fs.value == std::floor(fs.value)))
        throw f.Get("value").Error("frame_delay: expected a whole number of plant steps in [1, " + std::to_string(kRigMaxSensorDelay) + "]");
      f.Finish();
      s.faults.push_back(fs);
    }
  }
  if (auto list = rig.Find("stations")) {
    if (rig.Has("domain"))
      throw rig.Get("domain").Error("with 'stations' every station names its own domain (stations[i].domain)");
    s.stations = ParseStations(*list, s);
  }
  s.stations_down_timeout_s = rig.Double("stations_down_timeout_s", 60.0);
  if (!(s.stations_down_timeout_s > 0.0 && s.stations_down_timeout_s <= 3600.0))
    throw rig.Get("stations_down_timeout_s").Error("expected 0 < stations_down_timeout_s <= 3600");
  rig.Finish();
  return s;
}

}  // namespace clearance
