#include "pipeline/sequential_runner.h"

#include <fstream>

#include "pipeline/frame_chain.h"
#include "sequence/sequence_loader.h"
#include "tracking/track_json.h"

namespace aotrack::pipeline {

// The same chain the daemon runs in its stages (pipeline/frame_chain.h), one step after another.
core::Result<PipelineRunStats> run_pipeline(const std::filesystem::path& dir,
                                            const PipelineOptions& opt,
                                            const std::filesystem::path& tracks_file,
                                            const PipelineProgress& progress) {
  auto seq = sequence::load_sequence(dir);
  if (!seq) return seq.error();
  auto chain_r = FrameChain::create(*seq, opt);
  if (!chain_r) return chain_r.error();
  FrameChain& chain = **chain_r;
  const core::MetaFeed feed = seq->make_meta_feed();
  std::ofstream out(tracks_file);
  if (!out) return core::Error{tracks_file.string() + ": cannot open for writing"};
  const std::size_t total = chain.size();
  for (std::size_t row = 0; row < total; ++row) {
    FrameSet set = chain.make_set(row);
    if (auto s = chain.run_detection(set, feed.at(set.utc_ns)); !s) return s.error();
    auto r = chain.track(set);
    if (!r) return r.error();
    for (const auto& tr : r->tracks) out << tracking::track_to_json_line(tr) << '\n';
    if (progress) progress(static_cast<std::int64_t>(row + 1), static_cast<std::int64_t>(total));
  }
  out.close();
  if (!out) return core::Error{tracks_file.string() + ": write error"};
  return chain.stats();
}

}  // namespace aotrack::pipeline
