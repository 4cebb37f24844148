#pragma once
// Subcommand registration for the `clearance` executable. Each *_cmd.cc file adds its
// subcommands to the app; the callback runs after parsing and returns the process exit code.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace clearance::cli {

/// Exit codes of every subcommand (DESIGN.md contract).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRegression = 3;

/// The action a parsed subcommand runs; returns an exit code.
using Action = std::function<int()>;

/// Registers `name` on `app` with `description`; `setup` adds options and returns the action.
CLI::App* AddCommand(CLI::App& app, const std::string& name, const std::string& description,
                     const std::function<Action(CLI::App*)>& setup);

void RegisterModelCommands(CLI::App& app);
void RegisterRunCommands(CLI::App& app);
void RegisterSelfCheckCommand(CLI::App& app);
void RegisterServeCommand(CLI::App& app);
void RegisterDemoCommand(CLI::App& app);
void RegisterCompareCommand(CLI::App& app);
void RegisterMergeCommand(CLI::App& app);
void RegisterSubmitCommand(CLI::App& app);
void RegisterCheckCommand(CLI::App& app);
void RegisterConformanceCommand(CLI::App& app);
void RegisterReportCommand(CLI::App& app);

/// What `clearance report` writes (report_cmd.cc).
struct ReportArgs {
  std::string db;                      ///< results database
  std::vector<std::string> campaigns;  ///< ids or names; empty = the newest
  bool all = false;                    ///< every campaign, oldest first
  std::string out;                     ///< HTML file
  std::string pdf;                     ///< PDF file ("" = none)
  std::string baseline;                ///< DB[:CAMPAIGN] to compare with ("" = none)
};
/// Writes the report; returns the exit code (1 when the PDF was asked for and not printed).
/// Throws std::invalid_argument for bad input, db::CorruptError for a damaged database.
int WriteReport(const ReportArgs& args);

}  // namespace clearance::cli
