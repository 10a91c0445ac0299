// `aotrack info DIR`: validates and summarises a sequence; every problem with file and line.
#include <iostream>
#include <memory>

#include "app/command.h"
#include "sequence/sequence.h"
#include "sequence/sequence_check.h"
#include "terrain/dtm.h"

namespace aotrack::app {
namespace {

// The sequence's DTM must open as a raster the terrain module reads in full (a text file, a
// truncated GeoTIFF: errors here rather than a silently flat horizon at run time).
void check_dtm(sequence::SequenceCheck& c) {
  if (!c.description || c.description->dtm.empty()) return;
  const std::filesystem::path p = sequence::resolve_path(c.dir, c.description->dtm);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return;  // reported as missing by check_sequence
  if (auto dtm = terrain::Dtm::open(p.string()); !dtm) {
    c.problems.push_back(
        {core::Severity::kError, (c.dir / "sequence.yaml").string(), 0, dtm.error().message});
  }
}

}  // namespace

CommandAction add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "info",
      "Validate and summarise a sequence: cameras, frame counts, durations, rates, gaps, "
      "meta coverage at frame time, truth present, and every problem with file and line");
  auto dir = std::make_shared<std::string>();
  auto opt = std::make_shared<sequence::CheckOptions>();
  cmd->add_option("dir", *dir, "Sequence directory (holding sequence.yaml), or the sequence.yaml")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_flag("--decode-all", opt->decode_all_frames,
                "Decode every frame (slow); by default only the first of each camera");
  cmd->add_option("--max-listed", opt->max_listed_per_file,
                  "Problems listed per file before a summary line")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  return [dir, opt]() {
    sequence::SequenceCheck c = sequence::check_sequence(*dir, *opt);
    check_dtm(c);
    std::cout << sequence::format_sequence_check(c);
    // Exit 1 when the sequence has errors, so scripts can gate on it.
    return c.error_count() > 0 ? kExitFailure : kExitOk;
  };
}

}  // namespace aotrack::app
