#include "flare/flare_verifier.h"

#include <algorithm>
#include <tuple>

namespace aotrack::flare {

FlareVerifier::FlareVerifier(const FlareConfig& cfg, int image_width)
    : gate_px_(cfg.scaled(cfg.verify_gate_px, image_width)),
      gate_motion_fraction_(cfg.verify_gate_motion_fraction),
      max_offset_drift_px_(cfg.scaled(cfg.verify_max_offset_drift_px, image_width)),
      gate_radius_fraction_(cfg.verify_gate_radius_fraction),
      min_frames_(cfg.verify_min_frames),
      max_missed_(cfg.verify_max_missed),
      hold_frames_(cfg.verify_hold_frames) {}

int FlareVerifier::allowed_missed(const Track& tr) const {
  if (tr.hits < min_frames_) return max_missed_;
  return std::max(max_missed_, std::min(max_missed_ + tr.hits / 2, hold_frames_));
}

Flare FlareVerifier::declare(const Track& tr, const Eigen::Vector2d& centre_px,
                             double radius_px) const {
  Flare f;
  f.centre_px = centre_px;
  f.radius_px = radius_px;
  f.mask_radius_px = radius_px + tr.mask_extra_px;
  f.m = tr.m;
  f.track_id = tr.id;
  f.frames_seen = tr.hits;
  f.line_motion_px = tr.line_motion_px;
  f.confidence = std::min(1.0, static_cast<double>(tr.hits) / (2.0 * min_frames_));
  f.missed_frames = tr.missed;
  return f;
}

void FlareVerifier::reset() {
  tracks_.clear();
  next_id_ = 1;
  frames_ = 0;
  have_dir_ = false;
}

std::vector<Flare> FlareVerifier::update(const std::vector<FlareCandidate>& accepted,
                                         LineFrame line) {
  ++frames_;
  if (have_dir_ && line.d.dot(last_dir_) < 0) line.d = -line.d;
  last_dir_ = line.d;
  have_dir_ = true;

  // Every (track, candidate) pair inside the gate, nearest first; greedy one-to-one assignment.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  std::vector<Eigen::Vector2d> predicted(tracks_.size());
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = tracks_[t];
    predicted[t] = line.point(tr.m, tr.offset);
    const double gate = gate_px_ + gate_motion_fraction_ * (predicted[t] - tr.last_px).norm();
    for (std::size_t k = 0; k < accepted.size(); ++k) {
      const double size_allowance =
          gate_radius_fraction_ * std::min(tr.radius_px, accepted[k].radius_px);
      const double e = (accepted[k].centre_px - predicted[t]).norm();
      if (e > gate + size_allowance) continue;
      if (std::abs(line.offset(accepted[k].centre_px) - tr.offset_first) >
          max_offset_drift_px_ + size_allowance) {
        continue;
      }
      pairs.emplace_back(e, t, k);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> cand_track(accepted.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const auto& [e, t, k] : pairs) {
    if (track_used[t] || cand_track[k] >= 0) continue;
    track_used[t] = true;
    cand_track[k] = static_cast<int>(t);
  }

  std::vector<Flare> declared;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& tr = tracks_[t];
    if (track_used[t]) continue;
    ++tr.missed;
    if (tr.hits < min_frames_ || tr.missed > allowed_missed(tr)) continue;
    declared.push_back(declare(tr, predicted[t], tr.mean_radius_px));
  }
  for (std::size_t k = 0; k < accepted.size(); ++k) {
    const FlareCandidate& cand = accepted[k];
    const double m = line.m(cand.centre_px);
    const double o = line.offset(cand.centre_px);
    if (cand_track[k] < 0) {
      Track tr;
      tr.id = next_id_++;
      tr.m = m;
      tr.offset = o;
      tr.offset_first = o;
      tr.last_px = cand.centre_px;
      tr.radius_px = cand.radius_px;
      tr.mean_radius_px = cand.radius_px;
      tr.mask_extra_px = std::max(0.0, cand.mask_radius_px - cand.radius_px);
      tr.hits = 1;
      tracks_.push_back(tr);
      if (min_frames_ <= 1) declared.push_back(declare(tr, cand.centre_px, cand.radius_px));
      continue;
    }
    Track& tr = tracks_[static_cast<std::size_t>(cand_track[k])];
    tr.line_motion_px += (predicted[static_cast<std::size_t>(cand_track[k])] - tr.last_px).norm();
    tr.m = m;
    tr.offset = o;
    tr.last_px = cand.centre_px;
    tr.radius_px = cand.radius_px;
    tr.mask_extra_px = std::max(0.0, cand.mask_radius_px - cand.radius_px);
    tr.hits += 1;
    tr.mean_radius_px +=
        (cand.radius_px - tr.mean_radius_px) / static_cast<double>(std::min(tr.hits, 8));
    tr.missed = 0;
    if (tr.hits >= min_frames_) {
      declared.push_back(declare(tr, cand.centre_px, std::max(cand.radius_px, tr.mean_radius_px)));
    }
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [this](const Track& tr) { return tr.missed > allowed_missed(tr); }),
                tracks_.end());
  return declared;
}

}  // namespace aotrack::flare
