#include "clearance/compare/compare.h"

#include <string>
#include <vector>

#include "clearance/compare/detail.h"

namespace clearance::compare {

using namespace detail;  // NOLINT: the helpers of this library

namespace {

void RenameStrings(json* j, const std::string& from, const std::string& to) {
  if (j->is_string() && j->get<std::string>() == from) *j = to;
  if (j->is_array() || j->is_object())
    for (auto& e : *j) RenameStrings(&e, from, to);
}

/// Replaces every '/'-separated segment equal to `from` by `to`.
std::string RenameSegments(const std::string& path, const std::string& from, const std::string& to) {
  std::string out, seg;
  std::istringstream in(path);
  bool first = true;
  while (std::getline(in, seg, '/')) {
    out += (first ? "" : "/") + (seg == from ? to : seg);
    first = false;
  }
  return out;
}

/// When only the control law differs, stage settings and mu design point names that echo the
/// law's name (e.g. the mu study's schedule) are renamed to the baseline's so the stages match.
StoredRun WithBaselineLawName(StoredRun c, const std::string& from, const std::string& to) {
  for (auto& st : c.stages) {
    RenameStrings(&st.settings, from, to);
    for (auto& p : st.mu_peaks) p.design_point = RenameSegments(p.design_point, from, to);
  }
  return c;
}

json RunInfo(const StoredRun& r) {
  return {{"db", r.db},           {"campaign_id", r.id}, {"name", r.name},
          {"text_hash", r.text_hash}, {"status", r.status}, {"created_utc", r.created_utc}};
}

}  // namespace

json CompareRuns(const StoredRun& baseline, const StoredRun& candidate_as_stored, const CompareOptions& o) {
  const CampaignRelation rel = RelateCampaigns(baseline, candidate_as_stored);
  StoredRun candidate = candidate_as_stored;
  for (const auto& d : rel.differences)
    if (d["key"] == "scas" && rel.comparable)
      candidate = WithBaselineLawName(candidate_as_stored, d["candidate"].get<std::string>(),
                                      d["baseline"].get<std::string>());
  json report = {{"baseline", RunInfo(baseline)},
                 {"candidate", RunInfo(candidate)},
                 {"tolerances", {{"area", o.tolerance_area}, {"probability", o.tolerance_probability}}}};
  std::string law, where;
  for (const auto& d : rel.differences) {
    if (d["key"] == "scas") law = d["baseline"].get<std::string>() + " -> " + d["candidate"].get<std::string>();
    if (d.value("provenance", false)) where += (where.empty() ? "" : ", ") + d["key"].get<std::string>();
  }
  std::string message;
  if (rel.same_text) {
    message = "same campaign text (hash " + baseline.text_hash + ")";
  } else if (rel.comparable) {
    message = "same campaign, " +
              (!law.empty()     ? "control law differs (scas " + law + ")"
               : where.empty() ? std::string("texts differ only in description or formatting")
                               : "flown on other rig stations (" + where + ": provenance)") +
              "; hashes " + baseline.text_hash + " vs " + candidate.text_hash;
  } else {
    std::string keys;
    for (const auto& d : rel.differences) keys += (keys.empty() ? "" : ", ") + d["key"].get<std::string>();
    message = "not comparable: different campaigns (hash " + baseline.text_hash + " vs " +
              candidate.text_hash + "; differing keys: " + keys + ")";
    if (o.allow_different) message += "; comparing the matching stages anyway (--allow-different)";
  }
  report["campaign"] = {{"same_text", rel.same_text},
                        {"comparable", rel.comparable},
                        {"differences", rel.differences},
                        {"message", message}};
  report["comparable"] = rel.comparable || o.allow_different;
  std::vector<std::string> regressions, improvements, notes;
  json stages = json::array();
  if (report["comparable"].get<bool>()) {
    if (baseline.status != "completed")
      notes.push_back("the baseline campaign is " + baseline.status + ", not completed");
    for (const auto& b : baseline.stages) {
      const StoredStage* c = nullptr;
      for (const auto& x : candidate.stages)
        if (x.name == b.name && x.method == b.method) c = &x;
      json st = {{"name", b.name}, {"method", b.method}, {"baseline_status", b.status},
                 {"parameters", b.parameters}};
      if (!c) {
        st["comparable"] = false;
        st["candidate_status"] = nullptr;
        st["reason"] = "no stage '" + b.name + "' (" + b.method + ") in the candidate";
        if (rel.comparable) regressions.push_back("stage '" + b.name + "' (" + b.method + ") is missing in the candidate");
        stages.push_back(std::move(st));
        continue;
      }
      st["candidate_status"] = c->status;
      std::string mismatch = StageMismatch(b, *c);
      std::vector<std::string> stage_reg;
      if (b.status == "completed" && c->status != "completed")
        stage_reg.push_back("stage '" + b.name + "' (" + b.method + ") is " + c->status +
                            " in the candidate (completed in the baseline)");
      if (mismatch.empty()) {
        const bool boxes = !b.boxes.empty() || !c->boxes.empty();
        if (boxes) {
          st["criteria"] = json::array({CompareBoxes(b, *c, o, &stage_reg, &improvements)});
        } else if (!b.samples.empty() && b.method != "polynomial") {
          const bool gated = b.method != "probabilistic";
          st["criteria"] = ComparePoints(b, *c, o, gated, &stage_reg, &improvements, &mismatch);
        }
        if (!b.probabilities.empty())
          st["probabilities"] = CompareProbabilities(b, *c, o, &stage_reg, &improvements);
        if (!b.mu_peaks.empty()) {
          std::int64_t unchanged = 0;
          st["mu_peaks"] = CompareMu(b, *c, &stage_reg, &improvements, &unchanged);
          st["mu_peaks_unchanged"] = unchanged;
        }
        if (!b.hil_runs.empty() || !c->hil_runs.empty()) {
          json unmatched = {{"baseline_only", json::array()}, {"candidate_only", json::array()}};
          st["hil"] = CompareHil(b, *c, &stage_reg, &improvements, &unmatched);
          st["hil_unmatched"] = std::move(unmatched);
        }
      }
      st["comparable"] = mismatch.empty();
      if (!mismatch.empty()) {
        st["reason"] = mismatch;
        st.erase("criteria");
        notes.push_back("stage '" + b.name + "' (" + b.method + ") not compared: " + mismatch);
      }
      st["regressions"] = stage_reg;
      regressions.insert(regressions.end(), stage_reg.begin(), stage_reg.end());
      stages.push_back(std::move(st));
    }
    for (const auto& x : candidate.stages) {
      bool found = false;
      for (const auto& b : baseline.stages) found = found || (x.name == b.name && x.method == b.method);
      if (!found) notes.push_back("stage '" + x.name + "' (" + x.method + ") is new in the candidate");
    }
  }
  report["stages"] = std::move(stages);
  report["regression"] = !regressions.empty();
  report["regressions"] = regressions;
  report["improvements"] = improvements;
  report["notes"] = notes;
  return report;
}

int CompareExitCode(const json& report, bool fail_on_regression) {
  if (!report.value("comparable", false)) return kCompareNotComparable;
  if (fail_on_regression && report.value("regression", false)) return kCompareRegression;
  return kCompareOk;
}

}  // namespace clearance::compare
