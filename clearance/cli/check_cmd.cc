// `clearance check FILE...`: validates campaign files without running them (docs/cli.md): every
// check `clearance run` makes before it opens a database or starts a rig -- the campaign, every
// stage's settings, the rig section and, for a campaign that flies, the rig's channel names and
// bounds (the rig flier on the in-process rig: no DDS, no node) -- and what a run would cost:
// the evaluations each stage plans. Exit 0 when every file is valid, 2 when one is not (each
// bad file's located error is printed). `--json` for editors and pre-commit hooks.
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/cli/command.h"
#include "clearance/runner/method.h"
#include "clearance/util/error.h"
#include "rig/inprocess_rig.h"
#include "rig/rig_flier.h"

namespace clearance::cli {
namespace {

using nlohmann::json;

// The checks of one file: the report, and whether it passed.
json CheckOne(const std::string& path, bool* ok) {
  json r = {{"file", path}};
  try {
    const CampaignSpec spec = LoadCampaign(path);
    const std::vector<MethodPtr> methods = BuildMethods(spec);
    bool flies = false;
    for (const auto& m : methods) flies = flies || m->needs_rig();
    if (flies) {
      // The flier validates the law, the channel names of sensors/actuators/faults and the IDL
      // bounds against the plant at the nominal point; the in-process port starts nothing.
      clearrig::rig::InProcessRunPort port;
      const RigSection settings = spec.rig.stations.empty() ? spec.rig : spec.rig.ForStation(0);
      clearrig::rig::RigFlier flier(spec, settings, port);
    }
    json stages = json::array();
    std::int64_t total = 0;
    for (std::size_t i = 0; i < methods.size(); ++i) {
      const std::int64_t n = methods[i]->PlannedEvaluations();
      total += n;
      // 0: the method does not know in advance (adaptive: polynomial boxes, mu sweeps, the
      // randomized design's iterations).
      stages.push_back({{"name", spec.stages[i].name}, {"method", ToString(spec.stages[i].kind)}, {"evaluations", n},
                        {"planned", n > 0}, {"flies_rig", methods[i]->needs_rig()}});
    }
    r["ok"] = true;
    r["campaign"] = spec.name;
    r["hash"] = spec.hash;
    r["stages"] = stages;
    r["evaluations"] = total;
    r["rig_stations"] = flies ? std::max<std::size_t>(1, spec.rig.stations.size()) : 0;
  } catch (const InputError& e) {
    *ok = false;
    r["ok"] = false;
    r["error"] = {{"message", e.what()}, {"line", e.line()}, {"column", e.column()}, {"field", e.field()}};
  } catch (const std::logic_error& e) {  // core validation without a location (invalid_argument, out_of_range)
    *ok = false;
    r["ok"] = false;
    r["error"] = {{"message", e.what()}, {"line", 0}, {"column", 0}, {"field", ""}};
  }
  return r;
}

struct CheckArgs {
  std::vector<std::string> files;
  bool json = false;
};

int CheckCommand(const CheckArgs& a) {
  bool all_ok = true;
  json out = json::array();
  for (const std::string& f : a.files) {
    bool ok = true;
    json r = CheckOne(f, &ok);
    all_ok = all_ok && ok;
    if (!a.json) {
      if (ok) {
        std::cout << f << ": ok: campaign '" << r["campaign"].get<std::string>() << "', " << r["stages"].size()
                  << " stages, " << r["evaluations"].get<std::int64_t>() << " planned evaluations (";
        bool first = true;
        for (const auto& st : r["stages"]) {
          std::cout << (first ? "" : ", ") << st["name"].get<std::string>() << " "
                    << (st["planned"].get<bool>() ? std::to_string(st["evaluations"].get<std::int64_t>()) : std::string("adaptive"));
          first = false;
        }
        std::cout << ")";
        if (r["rig_stations"].get<std::size_t>() > 0) std::cout << "; flies on " << r["rig_stations"].get<std::size_t>() << " rig station(s)";
        std::cout << "\n";
      } else {
        // The located error, as `clearance run` prints it (file:line:column: field: message).
        std::cerr << "clearance: error: " << r["error"]["message"].get<std::string>() << "\n";
      }
    }
    out.push_back(std::move(r));
  }
  if (a.json) std::cout << out.dump(2) << std::endl;
  return all_ok ? kExitOk : kExitBadInput;
}

}  // namespace

void RegisterCheckCommand(CLI::App& app) {
  AddCommand(app, "check", "Validate campaign files without running them; print what a run would cost", [](CLI::App* cmd) {
    auto a = std::make_shared<CheckArgs>();
    cmd->add_option("files", a->files, "Campaign files (YAML, see docs/campaign.md)")->required();
    cmd->add_flag("--json", a->json, "One JSON report per file on stdout (ok, error {message, line, column, field}, stages, evaluations)");
    return [a] { return CheckCommand(*a); };
  });
}

}  // namespace clearance::cli
