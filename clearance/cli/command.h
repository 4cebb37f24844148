#pragma once
// Subcommand registration for the `clearance` executable. Each *_cmd.cc file adds its
// subcommands to the app; the callback runs after parsing and returns the process exit code.

#include <functional>
#include <string>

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

}  // namespace clearance::cli
