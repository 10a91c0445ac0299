#pragma once
// The replay of a recorded sequence as one time-ordered stream of events: every camera's frames
// and the nav and attitude samples, merged by their timestamps. At equal times meta comes
// before frames, so a frame's own sample has arrived when the frame does (as on board, where
// the meta feed runs ahead of the slower camera pipeline).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/time.h"
#include "sequence/sequence_loader.h"

namespace aotrack::sequence {

struct ReplayEvent {
  enum class Kind { kNav = 0, kAttitude = 1, kFrame = 2 };
  Kind kind = Kind::kFrame;
  core::UtcNs recorded_utc = 0;
  std::size_t camera = 0;  // kFrame: index into the sequence's cameras
  std::size_t index = 0;   // kFrame: row of the camera's frame table; meta: sample index
};

struct ReplayOptions {
  std::optional<std::string> camera;  // replay only this camera id
  bool with_meta = true;              // false: frames only (meta-less replay)
};

// Fails when the requested camera does not exist or has no frames.
core::Result<std::vector<ReplayEvent>> build_replay_schedule(const sequence::LoadedSequence& seq,
                                                             const ReplayOptions& options);

}  // namespace aotrack::sequence
