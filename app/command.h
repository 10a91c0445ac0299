#pragma once
// A subcommand of `aotrack`: it registers its options on a CLI11 subcommand and returns the
// action to run once the command line is parsed. Exit codes: 0 ok, 1 runtime failure,
// 2 bad command-line input (one line on stderr naming the argument).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace aotrack::app {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

using CommandAction = std::function<int()>;

// Prints "aotrack <command>: <message>" on stderr and returns kExitUsage.
int usage_error(const std::string& command, const std::string& message);

CommandAction add_sun_command(CLI::App& app);
CommandAction add_demo_command(CLI::App& app);
CommandAction add_flare_command(CLI::App& app);
CommandAction add_detect_command(CLI::App& app);
CommandAction add_sim_command(CLI::App& app);
CommandAction add_import_command(CLI::App& app);
CommandAction add_info_command(CLI::App& app);
CommandAction add_horizon_command(CLI::App& app);
CommandAction add_skymask_command(CLI::App& app);
CommandAction add_eval_command(CLI::App& app);
CommandAction add_run_command(CLI::App& app);
CommandAction add_config_command(CLI::App& app);
CommandAction add_contact_sheet_command(CLI::App& app);

}  // namespace aotrack::app
