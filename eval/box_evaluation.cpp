#include "eval/box_evaluation.h"

#include <algorithm>
#include <set>

namespace aotrack::eval {

namespace {

bool inside(const sequence::TruthBox& b, const Eigen::Vector2d& p, double grow) {
  return p.x() >= b.x - grow && p.x() <= b.x + b.width + grow && p.y() >= b.y - grow &&
         p.y() <= b.y + b.height + grow;
}

}  // namespace

BoxEvaluation evaluate_boxes(const std::vector<sequence::TruthBox>& boxes,
                             const std::vector<tracking::TrackReport>& tracks,
                             const std::map<std::int64_t, core::UtcNs>& frame_utc,
                             const BoxEvalOptions& o) {
  BoxEvaluation ev;
  // Valid track pixels per frame.
  std::map<std::int64_t, std::vector<const tracking::TrackReport*>> per_frame;
  for (const auto& t : tracks) {
    if (t.valid && t.pixel) per_frame[t.frame_index].push_back(&t);
  }
  std::map<std::int64_t, std::vector<const sequence::TruthBox*>> boxes_of_frame;
  for (const auto& b : boxes) boxes_of_frame[b.frame_index].push_back(&b);

  // Objects, in id order.
  const core::UtcNs t0 = frame_utc.empty() ? 0 : frame_utc.begin()->second;
  const auto skip_ns = static_cast<core::UtcNs>(o.skip_s * 1e9);
  std::map<int, BoxObjectScore> objects;
  ev.by_size = {{0, 16, 0, 0}, {16, 32, 0, 0}, {32, 64, 0, 0}, {64, 128, 0, 0}, {128, 1e9, 0, 0}};
  for (const auto& b : boxes) {
    BoxObjectScore& s = objects[b.object_id];
    s.object_id = b.object_id;
    if (s.object_class.empty()) s.object_class = b.object_class;
    const auto ft = frame_utc.find(b.frame_index);
    if (ft == frame_utc.end() || ft->second - t0 < skip_ns) continue;
    ++s.labelled_frames;
    bool tracked = false;
    if (const auto it = per_frame.find(b.frame_index); it != per_frame.end()) {
      for (const auto* t : it->second) tracked = tracked || inside(b, *t->pixel, o.grow_px);
    }
    const double size = std::max(b.width, b.height);
    for (auto& bin : ev.by_size) {
      if (size >= bin.min_px && size < bin.max_px) {
        ++bin.labelled;
        bin.tracked += tracked;
      }
    }
    if (!tracked) continue;
    ++s.tracked_frames;
    if (!s.first_tracked_frame || b.frame_index < *s.first_tracked_frame) {
      s.first_tracked_frame = b.frame_index;
    }
  }
  for (auto& [id, s] : objects) {
    s.tracked_fraction =
        s.labelled_frames > 0 ? static_cast<double>(s.tracked_frames) / s.labelled_frames : 0.0;
    ev.objects.push_back(s);
  }

  // False tracks: outside every grown box in more than half of their valid frames.
  std::map<std::int64_t, std::pair<int, int>> per_track;  // id -> (frames, inside)
  for (const auto& [frame, list] : per_frame) {
    const auto bit = boxes_of_frame.find(frame);
    for (const auto* t : list) {
      bool in = false;
      if (bit != boxes_of_frame.end()) {
        for (const auto* b : bit->second) in = in || inside(*b, *t->pixel, o.grow_px);
      }
      auto& c = per_track[t->id];
      ++c.first;
      c.second += in;
    }
  }
  ev.valid_tracks = static_cast<int>(per_track.size());
  for (const auto& [id, c] : per_track) {
    if (2 * c.second < c.first) {
      ++ev.false_tracks;
      ev.false_track_ids.push_back(id);
    }
  }
  return ev;
}

}  // namespace aotrack::eval
