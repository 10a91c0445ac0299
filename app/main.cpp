// aotrack: one executable, one subcommand per job (sun, demo, and later run, sim, eval, ...).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <vector>

#include "app/command.h"

namespace aotrack::app {

int usage_error(const std::string& command, const std::string& message) {
  std::cerr << "aotrack " << command << ": " << message << '\n';
  return kExitUsage;
}

}  // namespace aotrack::app

int main(int argc, char** argv) {
  using namespace aotrack::app;
  CLI::App app{
      "aotrack: detect and track aircraft in airborne camera images, keeping lens "
      "flares out of the tracks."};
  app.require_subcommand(1);
  app.fallthrough(false);
  std::vector<std::pair<CLI::App*, CommandAction>> commands;
  auto add = [&](CommandAction (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    CommandAction action = adder(app);
    commands.emplace_back(app.get_subcommands({}).at(before), std::move(action));
  };
  add(&add_sun_command);
  add(&add_demo_command);
  add(&add_flare_command);
  add(&add_detect_command);
  add(&add_sim_command);
  add(&add_import_command);
  add(&add_info_command);
  add(&add_horizon_command);
  add(&add_skymask_command);
  add(&add_eval_command);
  add(&add_run_command);
  add(&add_config_command);
  add(&add_contact_sheet_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string where = "";
    for (auto& [sub, action] : commands) {
      if (sub->parsed()) where = sub->get_name();
    }
    return usage_error(where.empty() ? std::string("(usage)") : where, e.what());
  }
  for (auto& [sub, action] : commands) {
    if (!sub->parsed()) continue;
    // The last line of defence: an exception (OpenCV's, the standard library's) that a command
    // let through ends it with a message and a failure code, never with an abort.
    try {
      return action();
    } catch (const std::exception& e) {
      std::cerr << "aotrack " << sub->get_name() << ": internal error: " << e.what() << '\n';
      return kExitFailure;
    }
  }
  return kExitUsage;
}
