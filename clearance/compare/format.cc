// The comparison report as text: what `clearance compare` prints without --json.
#include <set>
#include <sstream>
#include <string>

#include "clearance/compare/compare.h"
#include "clearance/compare/detail.h"

namespace clearance::compare {

using namespace detail;  // NOLINT: the helpers of this library

std::string FormatCompareReport(const json& r) {
  std::ostringstream os;
  auto run = [&](const char* label, const json& x) {
    os << label << x["db"].get<std::string>() << " campaign " << x["campaign_id"].get<std::int64_t>()
       << " '" << x["name"].get<std::string>() << "' (" << x["status"].get<std::string>() << ", "
       << x["created_utc"].get<std::string>() << ")\n";
  };
  run("baseline:  ", r["baseline"]);
  run("candidate: ", r["candidate"]);
  os << "campaign:  " << r["campaign"]["message"].get<std::string>() << "\n";
  for (const auto& d : r["campaign"]["differences"]) {
    os << "           " << d["key"].get<std::string>() << ": ";
    if (d["key"] == "description") os << "differs (free text)\n";
    else os << d["baseline"].get<std::string>() << " -> " << d["candidate"].get<std::string>() << "\n";
  }
  if (!r["comparable"].get<bool>()) {
    os << "result:    NOT COMPARABLE (use --allow-different to compare the matching stages)\n";
    return os.str();
  }
  for (const auto& st : r["stages"]) {
    os << "\nstage '" << st["name"].get<std::string>() << "' (" << st["method"].get<std::string>() << "): "
       << st["baseline_status"].get<std::string>() << " -> "
       << (st["candidate_status"].is_string() ? st["candidate_status"].get<std::string>() : std::string("missing"))
       << "\n";
    if (!st["comparable"].get<bool>()) {
      os << "  not compared: " << st["reason"].get<std::string>() << "\n";
      continue;
    }
    const std::vector<std::string> order = st.value("parameters", std::vector<std::string>{});
    for (const auto& e : st.value("criteria", json::array())) {
      const std::string flag = e["regression"].get<bool>() ? "  REGRESSION" : "";
      if (e["kind"] == "points") {
        const auto& b = e["baseline"];
        const auto& c = e["candidate"];
        os << "  " << e["criterion"].get<std::string>() << ": cleared " << b["cleared"] << "/" << b["n"]
           << " (" << Pct(Dbl(b["fraction"])) << ") -> " << c["cleared"] << "/" << c["n"] << " ("
           << Pct(Dbl(c["fraction"])) << "); lost " << e["lost"] << ", gained " << e["gained"]
           << (e["gated"].get<bool>() ? "" : e["criterion"] == "all" ? " (conjunction)" : " (listed, not gated: probabilistic stage)") << flag << "\n";
        const bool conjunction = e["criterion"] == "all" && !e["gated"].get<bool>();  // points listed above
        for (const auto& p : conjunction ? json::array() : e["lost_points"])
          os << "      lost   #" << p["index"] << " " << ParamsText(p["params"], order) << "  margin "
             << G(p["baseline_margin"]) << " -> " << (p["missing"].get<bool>() ? std::string("missing") : G(p["candidate_margin"])) << "\n";
        if (!conjunction && e["lost"].get<std::size_t>() > e["lost_points"].size())
          os << "      ... " << e["lost"].get<std::size_t>() - e["lost_points"].size() << " more lost\n";
        for (const auto& p : conjunction ? json::array() : e["gained_points"])
          os << "      gained #" << p["index"] << " " << ParamsText(p["params"], order) << "  margin "
             << G(p["baseline_margin"]) << " -> " << G(p["candidate_margin"]) << "\n";
      } else {
        os << "  " << e["criterion"].get<std::string>() << ": cleared volume "
           << Pct(e["baseline"]["cleared"].get<double>()) << " -> " << Pct(e["candidate"]["cleared"].get<double>())
           << " (not cleared " << Pct(e["baseline"]["not_cleared"].get<double>()) << " -> "
           << Pct(e["candidate"]["not_cleared"].get<double>()) << ", undetermined "
           << Pct(e["baseline"]["undetermined"].get<double>()) << " -> "
           << Pct(e["candidate"]["undetermined"].get<double>()) << "); lost "
           << Pct(e["lost_volume_fraction"].get<double>()) << ", gained "
           << Pct(e["gained_volume_fraction"].get<double>()) << flag << "\n";
        for (const auto& x : e["lost_boxes"]) {
          os << "      lost   box #" << x["index"];
          for (const auto& n : e["axes"])
            os << " " << n.get<std::string>() << "=[" << G(x["bounds"][n.get<std::string>()][0], 5) << ", "
               << G(x["bounds"][n.get<std::string>()][1], 5) << "]";
          os << " now " << x["candidate_labels"].dump() << " (" << Pct(x["changed_fraction_of_box"].get<double>())
             << " of the box)\n";
        }
        for (const auto& x : e["gained_boxes"]) {
          os << "      gained box #" << x["index"];
          for (const auto& n : e["axes"])
            os << " " << n.get<std::string>() << "=[" << G(x["bounds"][n.get<std::string>()][0], 5) << ", "
               << G(x["bounds"][n.get<std::string>()][1], 5) << "]";
          os << " was " << x["baseline_labels"].dump() << "\n";
        }
      }
    }
    for (const auto& p : st.value("probabilities", json::array())) {
      os << "  P(" << p["criterion"].get<std::string>() << ")";
      if (!Str(p, "gain_candidate").empty()) os << " of '" << Str(p, "gain_candidate") << "'";
      if (std::abs(Dbl(p["rho"]) - 1.0) > 1e-12) os << " at rho " << G(p["rho"]);
      os << ": " << G(p["baseline"]["p_hat"]) << " [" << G(p["baseline"]["ci_lo"])
         << ", " << G(p["baseline"]["ci_hi"]) << "]";
      if (p["candidate"].is_null()) {
        os << " -> missing";
      } else {
        os << " -> " << G(p["candidate"]["p_hat"]) << " [" << G(p["candidate"]["ci_lo"]) << ", "
           << G(p["candidate"]["ci_hi"]) << "]  delta " << G(p["delta"])
           << (p["significant"].get<bool>() ? " significant" : " (intervals overlap)");
      }
      os << (p["regression"].get<bool>() ? "  REGRESSION" : "") << "\n";
    }
    if (st.contains("mu_peaks")) {
      // Robustness peaks one per line; the other curves (magnitudes) only counted (see --json).
      std::set<std::string> other;
      std::size_t n_other = 0;
      for (const auto& m : st["mu_peaks"]) {
        if (!m["robustness"].get<bool>()) {
          ++n_other;
          other.insert(m["curve"].get<std::string>());
          continue;
        }
        const double b = Dbl(m["baseline"]["upper"]);
        const double c = m["candidate"].is_null() ? kNaN : Dbl(m["candidate"]["upper"]);
        os << "  " << m["design_point"].get<std::string>() << " " << m["curve"].get<std::string>()
           << " peak " << G(b) << " -> " << (m["candidate"].is_null() ? std::string("missing") : G(c))
           << (m["regression"].get<bool>() ? "  REGRESSION (was < 1)"
               : b >= 1 && c < 1             ? "  (now < 1)"
                                             : "")
           << "\n";
      }
      os << "  " << st["mu_peaks_unchanged"] << " mu peaks unchanged";
      if (n_other) {
        std::string names;
        for (const auto& n : other) names += (names.empty() ? "" : ", ") + n;
        os << "; " << n_other << " other curve peaks changed (" << names << ")";
      }
      os << "\n";
    }
    if (st.contains("hil")) {
      std::int64_t same = 0;
      for (const auto& h : st["hil"]) {
        if (!h["changed"].get<bool>()) {
          ++same;
          continue;
        }
        os << "  point " << h["point_index"] << " '" << h["label"].get<std::string>() << "' "
           << ParamsText(h["params"], order) << ": " << h["baseline"]["verdict"].get<std::string>() << " -> "
           << h["candidate"]["verdict"].get<std::string>() << " (rig margin " << G(h["baseline"]["margin"])
           << " -> " << G(h["candidate"]["margin"]) << ")"
           << (h["regression"].get<bool>() ? "  REGRESSION" : "") << "\n";
      }
      os << "  " << same << " HIL points with the same verdict";
      const auto& u = st["hil_unmatched"];
      if (!u["baseline_only"].empty() || !u["candidate_only"].empty())
        os << "; " << u["baseline_only"].size() << " flown only in the baseline, "
           << u["candidate_only"].size() << " only in the candidate (different worst cases)";
      os << "\n";
    }
  }
  for (const auto& n : r["notes"]) os << "note: " << n.get<std::string>() << "\n";
  const auto& regs = r["regressions"];
  if (regs.empty()) {
    os << "\nresult:    no regression";
    if (!r["improvements"].empty()) os << " (" << r["improvements"].size() << " improvements)";
    os << "\n";
  } else {
    os << "\nresult:    REGRESSION (" << regs.size() << ")\n";
    for (const auto& x : regs) os << "  - " << x.get<std::string>() << "\n";
  }
  return os.str();
}

}  // namespace clearance::compare
