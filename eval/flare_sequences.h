#pragma once
// The flare evaluation's input: simulated sequences with their flare truth (line, ghosts,
// visibility), and their frames read on demand.

#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/result.h"
#include "sequence/frame_reader.h"
#include "sequence/sequence_loader.h"
#include "sequence/truth_rows.h"

namespace aotrack::eval {

struct LoadedFlareSequence {
  sequence::LoadedSequence seq;
  std::string name;
  std::vector<sequence::FlareTruthRow> flare;
  std::multimap<std::pair<std::string, std::int64_t>, sequence::FlareGhostTruthRow> ghosts;
  std::multimap<std::pair<std::string, std::int64_t>, sequence::VisibilityTruthRow> visibility;
};

// The sequence in `dir` with its flare truth; fails naming the directory and the file.
core::Result<LoadedFlareSequence> load_flare_sequence(const std::filesystem::path& dir);

// Frame readers by (sequence, camera), opened on first use, with the row of each frame index.
class Frames {
 public:
  explicit Frames(const std::vector<LoadedFlareSequence>& seqs) : seqs_(seqs) {}
  core::Result<cv::Mat> read(std::size_t seq, const std::string& camera, std::int64_t index);

 private:
  struct Entry {
    std::unique_ptr<sequence::FrameReader> reader;
    std::map<std::int64_t, std::size_t> rows;
  };
  const std::vector<LoadedFlareSequence>& seqs_;
  std::map<std::pair<std::size_t, std::string>, Entry> readers_;
};

}  // namespace aotrack::eval
