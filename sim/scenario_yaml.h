#pragma once
// Scenario files (config/scenarios/*.yaml) -> sim::Scenario, validated: every error names the
// file, the line, the dotted key and the allowed range or values; unknown keys are errors.
// The keys are listed in docs/simulator.md. Thread-safe (no shared state).

#include <filesystem>
#include <string>

#include "core/result.h"
#include "sim/scenario.h"

namespace aotrack::sim {

core::Result<Scenario> load_scenario_yaml(const std::filesystem::path& file);
// `name` stands for the file in messages; relative paths resolve against base_dir.
core::Result<Scenario> parse_scenario_yaml(const std::string& text, const std::string& name,
                                           const std::filesystem::path& base_dir);

}  // namespace aotrack::sim
