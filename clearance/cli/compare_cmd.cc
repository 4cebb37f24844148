// `clearance compare BASELINE CANDIDATE`: the clearance regression gate (see docs/ci.md).
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "clearance/cli/command.h"
#include "clearance/compare/compare.h"

namespace clearance::cli {

using compare::CompareOptions;

void RegisterCompareCommand(CLI::App& app) {
  AddCommand(app, "compare",
             "Compare two stored runs stage by stage; with --fail-on-regression exit 3 when "
             "anything cleared before is not cleared now",
             [](CLI::App* cmd) {
               struct Args {
                 std::string baseline, candidate;
                 bool json = false, fail = false;
                 CompareOptions options;
               };
               auto a = std::make_shared<Args>();
               cmd->add_option("baseline", a->baseline,
                               "Baseline run: DB[:CAMPAIGN] (campaign id or name; default: the newest)")
                   ->required();
               cmd->add_option("candidate", a->candidate, "Candidate run: DB[:CAMPAIGN]")->required();
               cmd->add_flag("--json", a->json, "Print the comparison as JSON on stdout");
               cmd->add_flag("--fail-on-regression", a->fail,
                             "Exit 3 when anything cleared in the baseline is not cleared in the candidate");
               cmd->add_option("--tolerance-area", a->options.tolerance_area,
                               "Fraction of a stage's grid nodes or box volume that may be lost (0..1)")
                   ->check(CLI::Range(0.0, 1.0))
                   ->capture_default_str();
               cmd->add_option("--tolerance-probability", a->options.tolerance_probability,
                               "Significant drop of an empirical probability tolerated (0..1)")
                   ->check(CLI::Range(0.0, 1.0))
                   ->capture_default_str();
               cmd->add_flag("--allow-different", a->options.allow_different,
                             "Compare the matching stages even when the campaigns differ beyond the "
                             "control law (otherwise: not comparable, exit 2)");
               cmd->add_option("--max-listed", a->options.max_listed,
                               "Changed points or boxes listed per criterion")
                   ->check(CLI::Range(0, 100000))
                   ->capture_default_str();
               return [a]() -> int {
                 const compare::StoredRun base = compare::LoadRun(compare::ParseRunRef(a->baseline));
                 const compare::StoredRun cand = compare::LoadRun(compare::ParseRunRef(a->candidate));
                 const nlohmann::json report = compare::CompareRuns(base, cand, a->options);
                 if (a->json)
                   std::cout << report.dump(2) << std::endl;
                 else
                   std::cout << compare::FormatCompareReport(report) << std::flush;
                 const int rc = compare::CompareExitCode(report, a->fail);
                 if (rc == compare::kCompareNotComparable)
                   std::cerr << "clearance: compare: " << report["campaign"]["message"].get<std::string>() << "\n";
                 return rc;
               };
             });
}

}  // namespace clearance::cli
