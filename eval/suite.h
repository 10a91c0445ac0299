#pragma once
// The paper's Table I over a scenario library (`aotrack eval suite`): for every scenario file,
// simulate it (sim/, cached by a hash of the scenario file and the render size), run the full
// pipeline (pipeline/sequential_runner.h) with the lens flare filter off and on, score both runs
// (eval/track_evaluation.h), and write per scenario the first-track distance, TTC and false
// tracks for LFF off against LFF on, as markdown and CSV with PNG plots, beside the paper's
// figures. A scenario that cannot be simulated or run is listed with its error, not skipped
// silently. Single-threaded apart from what the simulator and detectors parallelise inside.
//
// Output folder:
//   table.md, table.csv                    the table and the targets' checks
//   distance.png, ttc.png, false_tracks.png
//   runs/<scenario>/lff_{off,on}/{tracks.jsonl, eval.json, eval.md}
//   sequences/<scenario>/                  the cached simulation (unless --cache elsewhere)

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "pipeline/sequential_runner.h"
#include "eval/track_evaluation.h"

namespace aotrack::eval {

struct SuiteOptions {
  std::filesystem::path scenarios_dir;
  std::filesystem::path out_dir;
  std::filesystem::path cache_dir;  // empty: out_dir / "sequences"
  std::string size;                 // "WxH" render size for the simulator; empty: the scenario's
  std::string only;                 // run only scenario files whose name contains this
  bool quiet = false;               // no progress on stderr
  bool simulate_only = false;       // fill the cache and stop: no pipeline runs, no table
  pipeline::PipelineOptions pipeline;         // lens_flare_filter is set per run
  EvalOptions evaluation;
};

struct RunFigures {
  bool ok = false;
  std::string error;                 // why the run failed
  std::optional<double> distance_m;  // first valid track of the first intruder
  std::optional<double> ttc_s;
  int false_tracks = 0;
  int flare_false_tracks = 0;
  std::optional<double> mota;
  double seconds = 0.0;  // wall time of the pipeline run
  double ms_per_frame = 0.0;
};

struct SuiteRow {
  std::string scenario;  // file stem
  char letter = '?';     // Table I letter (first character of the stem), '?' if none
  std::string type;      // "Head-on", "Crossing", ...
  std::string background;
  bool flares = false;  // the truth has lens-flare ghosts in some frame
  std::string intruder;
  std::string error;  // simulation failure
  bool cached = false;
  RunFigures off, on;
};

struct SuiteResult {
  std::vector<SuiteRow> rows;
  std::string markdown;
};

core::Result<SuiteResult> run_suite(const SuiteOptions& options);

}  // namespace aotrack::eval
