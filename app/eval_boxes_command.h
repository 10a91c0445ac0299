#pragma once
// `aotrack eval boxes`: tracks scored against the labelled boxes of real footage
// (eval/box_evaluation.h).

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>

namespace aotrack::app {

// Registers `boxes` on the `eval` command. The returned action runs it and gives its exit code
// when it was the parsed subcommand, nullopt otherwise.
std::function<std::optional<int>()> add_eval_boxes_subcommand(CLI::App& eval_cmd);

}  // namespace aotrack::app
