#include "eval/flare_sequences.h"

#include "sequence/sequence.h"
#include "sequence/sequence_csv.h"

namespace aotrack::eval {

namespace fs = std::filesystem;

core::Result<LoadedFlareSequence> load_flare_sequence(const fs::path& dir) {
  auto seq = sequence::load_sequence(dir);
  if (!seq) return core::Error{dir.string() + ": " + seq.error().message};
  LoadedFlareSequence out;
  out.seq = std::move(seq).value();
  out.name = out.seq.description.name.empty() ? dir.filename().string() : out.seq.description.name;
  const sequence::TruthSpec std_paths = sequence::standard_truth_paths();
  const sequence::TruthSpec& t = out.seq.description.truth;
  const fs::path flare_path = out.seq.resolve(t.flare.empty() ? std_paths.flare : t.flare);
  if (!fs::exists(flare_path)) {
    return core::Error{dir.string() + ": no flare truth (" + flare_path.string() + ")"};
  }
  auto flare = sequence::read_flare_truth_csv(flare_path);
  if (!flare) return core::Error{flare.error().message};
  out.flare = std::move(flare->rows);
  const fs::path ghost_path =
      out.seq.resolve(t.flare_ghosts.empty() ? std_paths.flare_ghosts : t.flare_ghosts);
  if (fs::exists(ghost_path)) {
    auto g = sequence::read_flare_ghosts_truth_csv(ghost_path);
    if (!g) return core::Error{g.error().message};
    for (auto& row : g->rows) out.ghosts.emplace(std::make_pair(row.camera, row.frame_index), row);
  }
  const fs::path vis_path =
      out.seq.resolve(t.visibility.empty() ? std_paths.visibility : t.visibility);
  if (fs::exists(vis_path)) {
    auto v = sequence::read_visibility_truth_csv(vis_path);
    if (!v) return core::Error{v.error().message};
    for (auto& row : v->rows) {
      out.visibility.emplace(std::make_pair(row.camera, row.frame_index), row);
    }
  }
  return out;
}

core::Result<cv::Mat> Frames::read(std::size_t seq, const std::string& camera, std::int64_t index) {
  auto key = std::make_pair(seq, camera);
  auto it = readers_.find(key);
  if (it == readers_.end()) {
    const auto& s = seqs_[seq].seq;
    const core::CameraSpec* spec = s.description.find_camera(camera);
    if (spec == nullptr) return core::Error{seqs_[seq].name + ": no camera " + camera};
    auto ts = s.timestamps.find(camera);
    if (ts == s.timestamps.end()) return core::Error{seqs_[seq].name + ": no frames of " + camera};
    auto r = sequence::FrameReader::open(s.dir, *spec, ts->second, sequence::FrameDepth::k8);
    if (!r) return core::Error{seqs_[seq].name + ": " + r.error().message};
    Entry e;
    e.reader = std::move(r).value();
    for (std::size_t row = 0; row < ts->second.size(); ++row)
      e.rows[ts->second[row].frame_index] = row;
    it = readers_.emplace(key, std::move(e)).first;
  }
  auto row = it->second.rows.find(index);
  if (row == it->second.rows.end()) {
    return core::Error{seqs_[seq].name + ": frame " + std::to_string(index) + " of " + camera +
                       " not in its frame table"};
  }
  return it->second.reader->read(row->second);
}

}  // namespace aotrack::eval
