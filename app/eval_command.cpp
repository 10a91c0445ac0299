// `aotrack eval`: score tracks against a sequence's truth (`eval tracks`), the paper's Table I
// over the scenario library (`eval suite`), the flare stage (`eval flare`), the detectors
// (`eval detections`) and tracks against the labelled boxes of real footage (`eval boxes`).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "app/command.h"
#include "app/eval_boxes_command.h"
#include "app/eval_detections_command.h"
#include "app/eval_flare_command.h"
#include "config/algorithm_config.h"
#include "eval/eval_report.h"
#include "eval/sequence_truth.h"
#include "eval/suite.h"
#include "eval/track_evaluation.h"
#include "tracking/track_json.h"

namespace aotrack::app {
namespace {

struct TracksArgs {
  std::string sequence;
  std::string tracks;
  std::string json_out;
  std::string markdown_out;
  bool markdown = false;
  eval::EvalOptions options;
};

bool write_text(const std::string& path, const std::string& text, const std::string& what) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) {
    std::cerr << "aotrack eval: cannot write " << what << " to " << path << '\n';
    return false;
  }
  return true;
}

int run_tracks(const TracksArgs& a) {
  if (const auto e = a.options.validate(); !e.empty()) return usage_error("eval tracks", e[0]);
  auto truth = eval::SequenceTruth::load(a.sequence);
  if (!truth) {
    std::cerr << "aotrack eval tracks: " << truth.error().message << '\n';
    return kExitFailure;
  }
  auto tracks = tracking::read_tracks_jsonl(a.tracks);
  if (!tracks) {
    std::cerr << "aotrack eval tracks: " << tracks.error().message << '\n';
    return kExitFailure;
  }
  const eval::TrackEvaluation ev = eval::evaluate_tracks(*truth, *tracks, a.options);
  const std::string json = eval::evaluation_to_json(ev, a.options).dump(2) + "\n";
  const std::string md = eval::evaluation_to_markdown(ev);
  if (!a.json_out.empty() && !write_text(a.json_out, json, "the JSON")) return kExitFailure;
  if (!a.markdown_out.empty() && !write_text(a.markdown_out, md, "the markdown")) {
    return kExitFailure;
  }
  std::cout << (a.markdown ? md : json);
  return kExitOk;
}

}  // namespace

CommandAction add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval",
      "Score tracks, detections or the flare stage against truth; the paper's Table I suite");
  cmd->require_subcommand(1);

  auto* tr = cmd->add_subcommand(
      "tracks",
      "Per intruder: distance and TTC at the first valid track, false tracks; AOT AFDR, HFAR, "
      "EDR (angular matching, see docs/evaluation.md); CLEAR-MOT MOTA, MOTP, ID switches");
  auto a = std::make_shared<TracksArgs>();
  tr->add_option("--sequence", a->sequence, "Sequence directory with truth/ (aotrack sim output)")
      ->required()
      ->check(CLI::ExistingDirectory);
  tr->add_option("--tracks", a->tracks, "Tracks as JSON lines (docs/tracks-format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  tr->add_option("--json", a->json_out, "Also write the JSON report to this file");
  tr->add_option("--markdown-out", a->markdown_out, "Also write the markdown table to this file");
  tr->add_flag("--markdown", a->markdown, "Print the markdown table instead of the JSON");
  tr->add_option("--min-object-px", a->options.min_object_px,
                 "Smallest object size for matching, as AOT's 10 px box side [px]")
      ->capture_default_str();
  tr->add_option("--match-iou", a->options.match_iou,
                 "IoU for a match (angle <= size (1-iou)/(1+iou))")
      ->capture_default_str();
  tr->add_option("--aot-range", a->options.aot_range_m,
                 "AOT: intruders within this range count for AFDR and encounters [m]")
      ->capture_default_str();

  auto* su = cmd->add_subcommand(
      "suite",
      "The paper's Table I: simulate every scenario (cached), run the pipeline with the lens "
      "flare filter off and on, and tabulate distance, TTC and false tracks (markdown, CSV, PNG)");
  auto s = std::make_shared<eval::SuiteOptions>();
  auto scenarios = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  su->add_option("--scenarios", *scenarios, "Folder of scenario YAML files (config/scenarios)")
      ->required()
      ->check(CLI::ExistingDirectory);
  su->add_option("--out", *out, "Output folder: table.md, table.csv, plots, per-run reports")
      ->required();
  su->add_option("--cache", s->cache_dir,
                 "Where simulated sequences are kept between runs (default OUT/sequences)");
  su->add_option("--size", s->size,
                 "Render size WxH for the simulation, e.g. 1648x1236 (default: the scenario's)");
  su->add_option("--only", s->only, "Run only scenarios whose file name contains this text");
  auto algorithms_file = std::make_shared<std::string>();
  su->add_option("--config", *algorithms_file,
                 "YAML with flare:, detectors:, fusion:, tracking: sections "
                 "(docs/configuration.md), or a daemon configuration")
      ->check(CLI::ExistingFile);
  su->add_flag("--quiet", s->quiet, "No progress on stderr");
  su->add_flag("--simulate-only", s->simulate_only,
               "Only fill the cache with the simulated sequences (no pipeline runs, no table)");

  auto flare_action = add_eval_flare_subcommand(*cmd);
  auto detections_action = add_eval_detections_subcommand(*cmd);
  auto boxes_action = add_eval_boxes_subcommand(*cmd);
  return [cmd, tr, su, a, s, scenarios, out, algorithms_file, flare_action, detections_action,
          boxes_action]() {
    if (auto code = flare_action()) return *code;
    if (auto code = boxes_action()) return *code;
    if (auto code = detections_action()) return *code;
    if (tr->parsed()) return run_tracks(*a);
    if (su->parsed()) {
      s->scenarios_dir = *scenarios;
      s->out_dir = *out;
      if (!algorithms_file->empty()) {
        auto loaded = config::load_algorithm_config(*algorithms_file);
        if (!loaded) return usage_error("eval suite", "--config: " + loaded.error().message);
        s->pipeline.algorithms = std::move(*loaded);
      }
      auto r = eval::run_suite(*s);
      if (!r) {
        std::cerr << "aotrack eval suite: " << r.error().message << '\n';
        return kExitFailure;
      }
      if (s->simulate_only) {
        int failed = 0;
        for (const auto& row : r->rows) {
          if (!row.error.empty()) {
            std::cerr << "aotrack eval suite: " << row.scenario << ": " << row.error << '\n';
            ++failed;
          } else {
            std::cout << row.scenario << (row.cached ? ": cached\n" : ": simulated\n");
          }
        }
        return failed == 0 ? kExitOk : kExitFailure;
      }
      std::cout << r->markdown;
      return kExitOk;
    }
    return usage_error(cmd->get_name(),
                       "a subcommand is required: tracks, suite, flare, detections or boxes");
  };
}

}  // namespace aotrack::app
