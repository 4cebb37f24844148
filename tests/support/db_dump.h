#pragma once
// A stored database as comparable values: every row of every table of its campaigns, doubles as
// exact bit patterns, database ids left out. Two databases with equal dumps hold the same
// results (used by the shard/merge tests and tests/cluster/db_digest).

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "db/rows.h"
#include "db/sample_chunks.h"
#include "db/sqlite_util.h"

namespace clearrig::test_support {

// One stored campaign as comparable values: every row of every table, parameters and margins
// as exact doubles (bit patterns), ids left out.
struct Dump {
  std::map<std::string, std::string> rows;  // "stage/table/key" -> row text
};

inline std::string Bits(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  return std::to_string(u);
}

inline std::string Bits(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += Bits(x) + ",";
  return s;
}

inline Dump LoadDump(const std::string& path) {
  Dump d;
  clearrig::db::Connection c(path, /*read_only=*/true);
  const auto campaigns = clearrig::db::ReadCampaigns(c, 10, 0);
  if (campaigns.size() != 1) {
    d.rows["campaigns"] = std::to_string(campaigns.size()) + " campaigns (expected 1)";
    return d;
  }
  const auto& camp = campaigns.front();
  d.rows["campaign"] = camp.name + "|" + camp.status + "|" + camp.text_hash + "|" + std::to_string(camp.seed);
  for (const auto& st : clearrig::db::ReadStages(c, camp.id)) {
    const std::string k = std::to_string(st.index) + "/";
    d.rows[k + "stage"] = st.name + "|" + st.method + "|" + st.settings + "|" + st.status + "|" + st.summary + "|" +
                          std::to_string(st.evaluations);
    {
      auto& f = c.Use("SELECT criteria_pass FROM stages WHERE id = ?1");
      f.Bind(1, st.id);
      if (f.Step()) d.rows[k + "criteria_pass"] = f.Text(0);
      f.Reset();
    }
    clearrig::db::ForEachSample(c, st.id, st.parameters.size(), st.criteria.size(), [&](clearance::SampleRecord&& r) {
      std::string v;
      for (const auto& cv : r.verdicts) v += (cv.pass ? "P" : "F") + Bits(cv.margin) + ",";
      d.rows[k + "sample/" + std::to_string(r.index)] = Bits(r.params) + "|" + v + "|" + (r.pass ? "P" : "F") + Bits(r.min_margin);
    });
    for (const auto& b : clearrig::db::ReadBoxes(c, st.id))
      d.rows[k + "box/" + std::to_string(b.index)] = Bits(b.lo) + Bits(b.hi) + clearance::ToString(b.label) + Bits(b.margin) +
                                                     Bits(b.fit_error) + std::to_string(b.depth);
    for (const auto& p : clearrig::db::ReadProbabilities(c, st.id))
      d.rows[k + "prob/" + p.candidate + "/" + p.criterion + "/" + Bits(p.rho)] =
          std::to_string(p.n) + "/" + std::to_string(p.passes) + Bits(p.p_hat) + Bits(p.ci_lo) + Bits(p.ci_hi) +
          Bits(p.confidence) + Bits(p.chernoff_eps);
    int m = 0;
    for (const auto& p : clearrig::db::ReadMuPoints(c, st.id))
      d.rows[k + "mu/" + std::to_string(m++)] = p.design_point + "|" + p.curve + Bits(p.frequency_rad_s) + Bits(p.upper) + Bits(p.lower);
    for (const auto& h : clearrig::db::ReadHilRuns(c, st.id, 1000, 0))
      d.rows[k + "hil/" + std::to_string(h.point_index)] = h.label + "|" + Bits(h.params) + h.verdict + Bits(h.margin) +
                                                            (h.model_pass ? "P" : "F") + Bits(h.model_margin) + h.fault;
  }
  return d;
}

}  // namespace clearrig::test_support
