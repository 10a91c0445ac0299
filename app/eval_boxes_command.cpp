#include "app/eval_boxes_command.h"

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "eval/box_evaluation.h"
#include "sequence/sequence_loader.h"
#include "sequence/truth_boxes.h"
#include "tracking/track_json.h"

namespace aotrack::app {
namespace {

struct BoxesArgs {
  std::string sequence, tracks, json_out;
  eval::BoxEvalOptions options;
};

nlohmann::json to_json(const eval::BoxEvaluation& ev, const eval::BoxEvalOptions& o) {
  nlohmann::json j;
  j["options"] = {{"grow_px", o.grow_px}, {"skip_s", o.skip_s}};
  j["objects"] = nlohmann::json::array();
  for (const auto& s : ev.objects) {
    j["objects"].push_back(
        {{"object_id", s.object_id},
         {"class", s.object_class},
         {"labelled_frames", s.labelled_frames},
         {"tracked_frames", s.tracked_frames},
         {"tracked_fraction", s.tracked_fraction},
         {"first_tracked_frame", s.first_tracked_frame ? nlohmann::json(*s.first_tracked_frame)
                                                       : nlohmann::json(nullptr)}});
  }
  j["valid_tracks"] = ev.valid_tracks;
  j["false_tracks"] = ev.false_tracks;
  j["false_track_ids"] = ev.false_track_ids;
  j["by_size"] = nlohmann::json::array();
  for (const auto& b : ev.by_size) {
    j["by_size"].push_back(
        {{"min_px", b.min_px},
         {"max_px", b.max_px < 1e8 ? nlohmann::json(b.max_px) : nlohmann::json(nullptr)},
         {"labelled", b.labelled},
         {"tracked", b.tracked}});
  }
  return j;
}

int run_boxes(const BoxesArgs& a) {
  auto seq = sequence::load_sequence(a.sequence);
  if (!seq) {
    std::cerr << "aotrack eval boxes: " << seq.error().message << '\n';
    return kExitFailure;
  }
  if (seq->description.truth.boxes.empty()) {
    std::cerr << "aotrack eval boxes: " << a.sequence
              << ": sequence.yaml lists no truth.boxes (aotrack import video --labels)\n";
    return kExitFailure;
  }
  if (seq->description.cameras.size() != 1) {
    std::cerr << "aotrack eval boxes: " << a.sequence
              << ": boxes need a one-camera sequence, it has " << seq->description.cameras.size()
              << '\n';
    return kExitFailure;
  }
  auto boxes = sequence::read_box_labels(seq->resolve(seq->description.truth.boxes));
  if (!boxes) {
    std::cerr << "aotrack eval boxes: " << boxes.error().message << '\n';
    return kExitFailure;
  }
  auto tracks = tracking::read_tracks_jsonl(a.tracks);
  if (!tracks) {
    std::cerr << "aotrack eval boxes: " << tracks.error().message << '\n';
    return kExitFailure;
  }
  std::map<std::int64_t, core::UtcNs> frame_utc;
  for (const auto& ft : seq->timestamps.begin()->second) frame_utc[ft.frame_index] = ft.utc_ns;
  const eval::BoxEvaluation ev = eval::evaluate_boxes(*boxes, *tracks, frame_utc, a.options);
  const std::string json = to_json(ev, a.options).dump(2) + "\n";
  if (!a.json_out.empty()) {
    std::ofstream out(a.json_out);
    out << json;
    out.close();
    if (!out) {
      std::cerr << "aotrack eval boxes: cannot write " << a.json_out << '\n';
      return kExitFailure;
    }
  }
  std::cout << json;
  return kExitOk;
}

}  // namespace

std::function<std::optional<int>()> add_eval_boxes_subcommand(CLI::App& eval_cmd) {
  auto* cmd = eval_cmd.add_subcommand(
      "boxes",
      "Tracks against the labelled boxes of real footage: per object the tracked fraction of its "
      "labelled frames, false tracks, tracked fraction by box size");
  auto a = std::make_shared<BoxesArgs>();
  cmd->add_option("--sequence", a->sequence, "Sequence with truth.boxes (aotrack import video)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--tracks", a->tracks, "Tracks as JSON lines (docs/tracks-format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", a->json_out, "Also write the JSON report to this file");
  cmd->add_option("--grow-px", a->options.grow_px, "A track inside a box grown by this [px]")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--skip-s", a->options.skip_s,
                  "Labelled frames from this long after the first frame on [s]")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  return [cmd, a]() -> std::optional<int> {
    if (!cmd->parsed()) return std::nullopt;
    return run_boxes(*a);
  };
}

}  // namespace aotrack::app
