#include "sequence/replay_schedule.h"

#include <algorithm>

namespace aotrack::sequence {

core::Result<std::vector<ReplayEvent>> build_replay_schedule(const sequence::LoadedSequence& seq,
                                                             const ReplayOptions& options) {
  std::vector<ReplayEvent> ev;
  bool found_camera = !options.camera.has_value();
  const auto& cams = seq.description.cameras;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    if (options.camera && cams[c].id != *options.camera) continue;
    found_camera = true;
    const auto it = seq.timestamps.find(cams[c].id);
    if (it == seq.timestamps.end()) continue;
    for (std::size_t r = 0; r < it->second.size(); ++r) {
      ev.push_back({ReplayEvent::Kind::kFrame, it->second[r].utc_ns, c, r});
    }
  }
  if (!found_camera) {
    std::string ids;
    for (const auto& cam : cams) ids += (ids.empty() ? "" : ", ") + cam.id;
    return core::Error{"camera '" + *options.camera + "' is not in the sequence (it has: " + ids +
                       ")"};
  }
  if (ev.empty()) return core::Error{"the sequence has no frames to replay"};
  if (options.with_meta) {
    for (std::size_t i = 0; i < seq.nav.size(); ++i) {
      ev.push_back({ReplayEvent::Kind::kNav, seq.nav[i].utc_ns, 0, i});
    }
    for (std::size_t i = 0; i < seq.attitude.size(); ++i) {
      ev.push_back({ReplayEvent::Kind::kAttitude, seq.attitude[i].utc_ns, 0, i});
    }
  }
  std::stable_sort(ev.begin(), ev.end(), [](const ReplayEvent& a, const ReplayEvent& b) {
    if (a.recorded_utc != b.recorded_utc) return a.recorded_utc < b.recorded_utc;
    return static_cast<int>(a.kind) < static_cast<int>(b.kind);
  });
  return ev;
}

}  // namespace aotrack::sequence
