#pragma once
// `aotrack eval detections`: the detectors scored frame by frame against a simulated sequence's
// truth (eval/detection_evaluation.h), with the lens flare filter off and on.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>

namespace aotrack::app {

// Registers `detections` on the `eval` command. The returned action runs it and gives its exit
// code when it was the parsed subcommand, nullopt otherwise.
std::function<std::optional<int>()> add_eval_detections_subcommand(CLI::App& eval_cmd);

}  // namespace aotrack::app
