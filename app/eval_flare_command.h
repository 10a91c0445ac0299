#pragma once
// `aotrack eval flare`: the lens flare evaluation (eval/flare_evaluation.h) as a subcommand of
// `aotrack eval`.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>

namespace aotrack::app {

// Registers `flare` on the `eval` command. The returned action runs it and gives its exit code
// when it was the parsed subcommand, nullopt otherwise.
std::function<std::optional<int>()> add_eval_flare_subcommand(CLI::App& eval_cmd);

}  // namespace aotrack::app
