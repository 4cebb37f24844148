#include "clearance/compare/campaign_relation.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace clearance::compare {

using nlohmann::json;

namespace {

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool SameYaml(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  switch (a.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return true;
    case YAML::NodeType::Scalar: {
      if (a.Scalar() == b.Scalar()) return true;
      double x = 0, y = 0;
      return ParseNumber(a.Scalar(), &x) && ParseNumber(b.Scalar(), &y) && x == y;
    }
    case YAML::NodeType::Sequence: {
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!SameYaml(a[i], b[i])) return false;
      return true;
    }
    case YAML::NodeType::Map: {
      if (a.size() != b.size()) return false;
      for (const auto& kv : a) {
        const YAML::Node other = b[kv.first.as<std::string>()];
        if (!other.IsDefined() || !SameYaml(kv.second, other)) return false;
      }
      return true;
    }
  }
  return false;
}

std::string Compact(const YAML::Node& n) {
  if (!n.IsDefined()) return "(absent)";
  std::string s;
  if (n.IsScalar()) {
    s = n.Scalar();
  } else {
    YAML::Emitter e;
    e.SetMapFormat(YAML::Flow);
    e.SetSeqFormat(YAML::Flow);
    e << n;
    s = e.c_str();
  }
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& ch : s)
    if (ch == '\n') ch = ' ';
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

// Keys of the rig section that say where the points fly, not what is flown (docs/hil.md,
// "Several rig stations"): a difference in them is provenance.
const char* const kRigProvenanceKeys[] = {"stations", "stations_down_timeout_s", "domain"};

// The rig section without its provenance keys (a copy; an absent or non-map section as it is).
YAML::Node RigWhat(const YAML::Node& rig) {
  if (!rig.IsDefined() || !rig.IsMap()) return rig;
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : rig) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(std::begin(kRigProvenanceKeys), std::end(kRigProvenanceKeys), k) == std::end(kRigProvenanceKeys))
      out[k] = kv.second;
  }
  return out;
}

}  // namespace

CampaignRelation RelateCampaigns(const StoredRun& baseline, const StoredRun& candidate) {
  CampaignRelation rel;
  rel.same_text = baseline.text_hash == candidate.text_hash;
  if (rel.same_text) {
    rel.comparable = true;
    return rel;
  }
  YAML::Node a, b;
  try {
    a = YAML::Load(baseline.text);
    b = YAML::Load(candidate.text);
  } catch (const YAML::Exception&) {
    rel.differences.push_back({{"key", "(text)"}, {"baseline", baseline.text_hash}, {"candidate", candidate.text_hash}});
    return rel;
  }
  if (!a.IsMap() || !b.IsMap()) {
    rel.differences.push_back({{"key", "(text)"}, {"baseline", baseline.text_hash}, {"candidate", candidate.text_hash}});
    return rel;
  }
  std::vector<std::string> keys;
  for (const auto& kv : a) keys.push_back(kv.first.as<std::string>());
  for (const auto& kv : b) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  }
  bool only_law = true;
  const YAML::Node& ca = a;
  const YAML::Node& cb = b;
  for (const auto& k : keys) {
    const YAML::Node x = ca[k], y = cb[k];
    if (x.IsDefined() && y.IsDefined() && SameYaml(x, y)) continue;
    if (!x.IsDefined() && !y.IsDefined()) continue;
    if (k == "rig" && x.IsDefined() && y.IsDefined() && SameYaml(RigWhat(x), RigWhat(y))) {
      // The same rig settings on other stations or domains: provenance, still the same campaign.
      for (const char* p : kRigProvenanceKeys) {
        const YAML::Node px = x.IsMap() ? x[p] : YAML::Node(), py = y.IsMap() ? y[p] : YAML::Node();
        if ((px.IsDefined() || py.IsDefined()) && !(px.IsDefined() && py.IsDefined() && SameYaml(px, py)))
          rel.differences.push_back({{"key", std::string("rig.") + p}, {"baseline", Compact(px)}, {"candidate", Compact(py)},
                                     {"provenance", true}});
      }
      continue;
    }
    rel.differences.push_back({{"key", k}, {"baseline", Compact(x)}, {"candidate", Compact(y)}});
    if (k != "scas" && k != "description") only_law = false;
  }
  rel.comparable = only_law;
  return rel;
}

}  // namespace clearance::compare
