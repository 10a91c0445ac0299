#include "app/eval_detections_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "app/command.h"
#include "eval/detection_evaluation.h"

namespace aotrack::app {

namespace {

struct DetectionsArgs {
  std::string sequence;
  std::string lff = "both";
  bool no_differencing = false;
  bool no_dtm = false;
  std::int64_t max_frames = 0;
  std::string json_out;
  bool quiet = false;
};

int run_detections(const DetectionsArgs& a, eval::DetectionEvalOptions opt) {
  const std::string name = "eval detections";
  if (const auto e = opt.validate(); !e.empty()) return usage_error(name, e.front());
  opt.pipeline.differencing = !a.no_differencing;
  opt.pipeline.use_dtm = !a.no_dtm;
  if (a.max_frames > 0) opt.pipeline.max_frames = a.max_frames;
  std::vector<bool> lff_runs;
  if (a.lff != "on") lff_runs.push_back(false);
  if (a.lff != "off") lff_runs.push_back(true);
  std::vector<eval::DetectionEvalReport> reports;
  nlohmann::json j = nlohmann::json::array();
  for (const bool lff : lff_runs) {
    opt.pipeline.lens_flare_filter = lff;
    pipeline::PipelineProgress progress;
    if (!a.quiet) {
      progress = [lff](std::int64_t done, std::int64_t total) {
        if (done == total || done % 50 == 0) {
          std::cerr << "  LFF " << (lff ? "on" : "off") << ": " << done << "/" << total << '\n';
        }
      };
    }
    auto r = eval::evaluate_detections(a.sequence, opt, progress);
    if (!r) {
      std::cerr << "aotrack " << name << ": " << r.error().message << '\n';
      return kExitFailure;
    }
    j.push_back(eval::detection_report_json(*r));
    reports.push_back(std::move(*r));
  }
  if (!a.json_out.empty()) {
    std::ofstream out(a.json_out);
    out << j.dump(2) << '\n';
    out.close();
    if (!out) {
      std::cerr << "aotrack " << name << ": --json: cannot write " << a.json_out << '\n';
      return kExitFailure;
    }
  }
  std::cout << eval::detection_report_markdown(reports);
  return kExitOk;
}

}  // namespace

std::function<std::optional<int>()> add_eval_detections_subcommand(CLI::App& eval_cmd) {
  auto* cmd = eval_cmd.add_subcommand(
      "detections",
      "The detectors frame by frame against a simulated sequence's truth: detection rate by "
      "range and false detections per frame, with the lens flare filter off and on");
  auto a = std::make_shared<DetectionsArgs>();
  auto opt = std::make_shared<eval::DetectionEvalOptions>();
  cmd->add_option("--sequence", a->sequence,
                  "Sequence directory with truth/visibility.csv (aotrack sim output)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--lff", a->lff, "Lens flare filter: off, on, or both (two runs side by side)")
      ->check(CLI::IsMember({"off", "on", "both"}))
      ->capture_default_str();
  cmd->add_option("--range-edges", opt->range_edges_m, "Range bin edges [m], increasing")
      ->delimiter(',');
  cmd->add_option("--match-px", opt->match_px,
                  "A detection matches within this + half the apparent wingspan [px]")
      ->capture_default_str();
  cmd->add_option("--max-frames", a->max_frames, "Stop after this many frames (0 = all)")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(100000000)));
  cmd->add_flag("--no-differencing", a->no_differencing, "Run the morphological detector only");
  cmd->add_flag("--no-dtm", a->no_dtm, "Sky region from the ellipsoid's horizon, not the DTM");
  cmd->add_option("--json", a->json_out, "Also write the reports (a JSON array) to this file");
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  return [cmd, a, opt]() -> std::optional<int> {
    if (!cmd->parsed()) return std::nullopt;
    return run_detections(*a, *opt);
  };
}

}  // namespace aotrack::app
