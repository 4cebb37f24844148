#pragma once
// Internal to the comparison library: number formatting and matching helpers shared by the
// per-family comparators (compare_*.cc), the report and its text form. Not a public header.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/compare/compare.h"

namespace clearance::compare::detail {

using nlohmann::json;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A finite double as a JSON number, anything else as null.
inline json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
/// A JSON number as a double, anything else as NaN.
inline double Dbl(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }
/// The string member `key` of `j`, "" when absent or not a string.
inline std::string Str(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

inline json ParamsObject(const std::vector<std::string>& names, const std::vector<double>& v) {
  json o = json::object();
  for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) o[names[k]] = Num(v[k]);
  return o;
}

inline bool Close(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::abs(a - b) <= 1e-9 * (1.0 + std::max(std::abs(a), std::abs(b)));
}

inline bool SameVector(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!Close(a[k], b[k])) return false;
  return true;
}

/// Why two stages of the same name and method cannot be compared point by point ("" if they can).
inline std::string StageMismatch(const StoredStage& b, const StoredStage& c) {
  if (b.parameters != c.parameters) return "the stages have different parameters";
  if (!SameVector(b.lo, c.lo) || !SameVector(b.hi, c.hi))
    return "the stages have different parameter ranges";
  if (b.settings != c.settings)
    return "the stage settings differ (" + b.settings.dump() + " vs " + c.settings.dump() + ")";
  return "";
}

inline int IndexOf(const std::vector<std::string>& v, const std::string& s) {
  auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

inline std::string Pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f%%", 100.0 * f);
  return buf;
}
inline std::string G(double v, int digits = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
inline std::string G(const json& v, int digits = 4) { return G(Dbl(v), digits); }

/// "name=value ..." in `order` (then any other keys of `params`).
inline std::string ParamsText(const json& params, const std::vector<std::string>& order = {}) {
  std::string s;
  for (const auto& n : order)
    if (params.contains(n)) s += (s.empty() ? "" : " ") + n + "=" + G(params[n], 6);
  for (const auto& kv : params.items())
    if (std::find(order.begin(), order.end(), kv.key()) == order.end())
      s += (s.empty() ? "" : " ") + kv.key() + "=" + G(kv.value(), 6);
  return s;
}

// One comparator per method family: each returns its JSON section of the stage and appends the
// regressions and improvements it finds (one sentence each, naming the stage and criterion).

/// Sample-based stages (grid, nominal, probabilistic samples), per criterion; sets *mismatch
/// when the same sample index lies at different parameter values in the two runs.
json ComparePoints(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                   bool gated, std::vector<std::string>* regressions,
                   std::vector<std::string>* improvements, std::string* mismatch);
/// Box maps (polynomial): label volumes and the cleared volume lost or gained, by overlap.
json CompareBoxes(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                  std::vector<std::string>* regressions, std::vector<std::string>* improvements);
/// Probability estimates: significant only when the Clopper-Pearson intervals are disjoint.
json CompareProbabilities(const StoredStage& b, const StoredStage& c, const CompareOptions& o,
                          std::vector<std::string>* regressions,
                          std::vector<std::string>* improvements);
/// Mu peaks; *unchanged counts the peaks that did not move.
json CompareMu(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
               std::vector<std::string>* improvements, std::int64_t* unchanged);
/// HIL verdicts at the same parameter values; *unmatched lists points flown in one run only.
json CompareHil(const StoredStage& b, const StoredStage& c, std::vector<std::string>* regressions,
                std::vector<std::string>* improvements, json* unmatched);

}  // namespace clearance::compare::detail
