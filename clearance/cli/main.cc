// The `clearance` executable: run campaigns, serve results, inspect models.
#include <algorithm>
#include <exception>
#include <iostream>
#include <map>
#include <memory>

#include "clearance/cli/command.h"
#include "clearance/util/error.h"
#include "clearance/util/log.h"
#include "db/sqlite_util.h"

#ifndef CLEARRIG_VERSION
#define CLEARRIG_VERSION "0.0.0"
#endif

namespace clearance::cli {
namespace {
std::map<CLI::App*, Action>& Actions() {
  static std::map<CLI::App*, Action> actions;
  return actions;
}
}  // namespace

CLI::App* AddCommand(CLI::App& app, const std::string& name, const std::string& description,
                     const std::function<Action(CLI::App*)>& setup) {
  CLI::App* sub = app.add_subcommand(name, description);
  Actions()[sub] = setup(sub);
  return sub;
}

}  // namespace clearance::cli

int main(int argc, char** argv) {
  using namespace clearance;
  CLI::App app{"ClearRig clearance: sweep uncertain parameters, fly test points on the HIL rig, "
               "store verdicts and serve clearance maps.",
               "clearance"};
  app.set_version_flag("--version", std::string("clearance ") + CLEARRIG_VERSION);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "Log threshold on stderr: debug, info, warn, error, off")
      ->capture_default_str();
  app.require_subcommand(1);
  app.fallthrough();
  cli::RegisterModelCommands(app);
  cli::RegisterRunCommands(app);
  cli::RegisterSelfCheckCommand(app);
  cli::RegisterServeCommand(app);
  cli::RegisterDemoCommand(app);
  cli::RegisterCompareCommand(app);
  cli::RegisterMergeCommand(app);
  cli::RegisterSubmitCommand(app);
  cli::RegisterCheckCommand(app);
  cli::RegisterConformanceCommand(app);
  cli::RegisterReportCommand(app);
  // An unknown subcommand is named in the error (CLI11 alone only says one is required).
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--log-level") {
      ++i;
      continue;
    }
    if (arg.empty() || arg[0] == '-') continue;
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), arg) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::cerr << "clearance: error: unknown subcommand '" << arg << "'; expected one of: " << list
                << "\nRun with --help for more information.\n";
      return cli::kExitBadInput;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help/version (rc 0) or the parse error (rc != 0)
    return rc == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  try {
    log::Threshold() = log::ParseLevel(log_level);
    // The deepest selected subcommand with an action runs.
    CLI::App* selected = &app;
    for (;;) {
      auto subs = selected->get_subcommands();
      if (subs.empty()) break;
      selected = subs.front();
    }
    auto it = cli::Actions().find(selected);
    if (it == cli::Actions().end() || !it->second) {
      std::cerr << selected->help();
      return cli::kExitBadInput;
    }
    return it->second();
  } catch (const clearrig::db::CorruptError& e) {  // a damaged database given as input
    log::Error(e.what());
    return cli::kExitBadInput;
  } catch (const std::invalid_argument& e) {  // includes clearance::InputError
    log::Error(e.what());
    return cli::kExitBadInput;
  } catch (const std::out_of_range& e) {
    log::Error(e.what());
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    log::Error(e.what());
    return cli::kExitFailure;
  }
}
