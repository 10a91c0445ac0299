#include "app/eval_flare_command.h"

#include <iostream>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "app/command.h"
#include "eval/flare_evaluation.h"

namespace aotrack::app {

std::function<std::optional<int>()> add_eval_flare_subcommand(CLI::App& eval_cmd) {
  auto* fl = eval_cmd.add_subcommand(
      "flare",
      "The paper's lens flare evaluation (Fig. 8-11) over simulated sequences with truth: "
      "angular error against window width, method, time, date, position and attitude offsets");
  auto o = std::make_shared<eval::FlareEvalOptions>();
  auto seqs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto no_check = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  fl->add_option("--sequence", *seqs,
                 "Sequence directory with truth/flare.csv (aotrack sim output); repeatable")
      ->required()
      ->check(CLI::ExistingDirectory);
  fl->add_option("--out", *out,
                 "Output folder: flare_eval.md, flare_eval.json, fig8_width.png, "
                 "fig9_methods.png, fig10_*.png, fig11_*.png")
      ->required();
  fl->add_option("--max-frames", o->max_frames,
                 "Flare frames to evaluate, spread evenly over all (0 = all)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  fl->add_option("--min-ghosts", o->min_ghosts,
                 "A frame is a flare frame with at least this many ghosts in the truth")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  fl->add_option("--min-sun-visible", o->min_sun_visible,
                 "... and with the sun at least this visible through cloud (truth/flare.csv "
                 "sun_visible: a sun behind a cloud makes no ghost)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  fl->add_flag("--no-intruder-check", *no_check,
               "Skip the sequential pass that counts intruders declared as flares");
  fl->add_flag("--quiet", *quiet, "No progress on stderr");
  return [fl, o, seqs, out, no_check, quiet]() -> std::optional<int> {
    if (!fl->parsed()) return std::nullopt;
    for (const auto& s : *seqs) o->sequences.emplace_back(s);
    o->out_dir = *out;
    o->intruder_check = !*no_check;
    // The stage runs on one core in the pipeline; measure its cost the same way.
    cv::setNumThreads(1);
    if (!*quiet) o->progress = [](const std::string& s) { std::cerr << "  " << s << '\n'; };
    if (const auto e = o->validate(); !e.empty()) return usage_error("eval flare", e.front());
    auto r = eval::run_flare_evaluation(*o);
    if (!r) {
      std::cerr << "aotrack eval flare: " << r.error().message << '\n';
      return kExitFailure;
    }
    std::cout << r->markdown;
    return kExitOk;
  };
}

}  // namespace aotrack::app
