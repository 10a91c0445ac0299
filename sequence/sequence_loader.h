#pragma once
// Loads a whole sequence directory: sequence.yaml, every camera's timestamps.csv, nav.csv and
// attitude.csv, and builds the meta feed. Truth files are read on demand by their users
// (sequence/sequence_csv.h). Frames are read by sequence/frame_reader.h.
//
// Errors stop at the first unusable file (named with its line); warnings from every file are
// collected. Thread-safe (no shared state).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "core/meta_feed.h"
#include "core/meta_samples.h"
#include "core/result.h"
#include "sequence/sequence.h"

namespace aotrack::sequence {

struct LoadedSequence {
  std::filesystem::path dir;  // the sequence directory
  sequence::SequenceDescription description;
  std::map<std::string, std::vector<core::FrameTimestamp>> timestamps;  // by camera id
  std::vector<core::NavSample> nav;                                     // file order
  std::vector<core::AttitudeSample> attitude;                           // file order
  core::Diagnostics warnings;

  // A meta feed with every sample pushed, options from the sequence's sources.
  core::MetaFeed make_meta_feed() const;
  std::filesystem::path resolve(const std::filesystem::path& p) const {
    return sequence::resolve_path(dir, p);
  }
};

// dir is the sequence directory (holding sequence.yaml), or the sequence.yaml itself.
core::Result<LoadedSequence> load_sequence(const std::filesystem::path& dir);

}  // namespace aotrack::sequence
