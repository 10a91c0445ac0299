// `aotrack config`: the configuration's reference page (docs/configuration.md) and a check of a
// configuration file that prints the effective algorithm parameters.
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <memory>
#include <string>

#include "app/command.h"
#include "config/algorithm_config.h"

namespace aotrack::app {

CommandAction add_config_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "config", "The configuration reference (docs/configuration.md) and a file's check");
  cmd->require_subcommand(1);
  auto* ref = cmd->add_subcommand(
      "reference", "Prints the reference page of every algorithm parameter (markdown)");
  auto* check = cmd->add_subcommand(
      "check",
      "Validates a configuration file (a daemon configuration, or one with only algorithm "
      "sections) and prints the effective algorithm parameters as YAML");
  auto file = std::make_shared<std::string>();
  check->add_option("FILE", *file, "The configuration file")->required();
  return [ref, check, file]() {
    if (ref->parsed()) {
      std::cout << config::configuration_reference_markdown();
      return kExitOk;
    }
    if (check->parsed()) {
      auto c = config::load_algorithm_config(*file);
      if (!c) {
        std::cerr << "aotrack config check: " << c.error().message << '\n';
        return kExitFailure;
      }
      YAML::Emitter e;
      e << YAML::BeginMap;
      config::emit_algorithm_sections(e, *c);
      e << YAML::EndMap;
      std::cout << e.c_str() << '\n';
      return kExitOk;
    }
    return kExitUsage;
  };
}

}  // namespace aotrack::app
