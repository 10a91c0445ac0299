#pragma once
// The track evaluation as JSON and as a markdown table (what `aotrack eval tracks` prints).

#include <nlohmann/json.hpp>
#include <string>

#include "eval/track_evaluation.h"

namespace aotrack::eval {

nlohmann::json evaluation_to_json(const TrackEvaluation& ev, const EvalOptions& options);
std::string evaluation_to_markdown(const TrackEvaluation& ev);

}  // namespace aotrack::eval
