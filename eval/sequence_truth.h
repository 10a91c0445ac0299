#pragma once
// The ground truth of a sequence as the track evaluation needs it: the frames (of the sequence's
// first camera, whose frame_index the tracks carry), the true ownship and intruder positions at
// any instant (linear interpolation between truth samples), the intruders' visibility per frame
// and camera, the lens-flare ghosts per frame and camera, and each camera's pixel angle.
// Immutable after construction; thread-safe to read.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/geodesy.h"
#include "core/result.h"
#include "core/time.h"
#include "sequence/truth_rows.h"

namespace aotrack::eval {

struct EvalFrame {
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
};

// Where an intruder is relative to the ownship at one instant.
struct RelativeTruth {
  Eigen::Vector3d bearing_ned{1, 0, 0};  // unit, from the true ownship position, NED there
  double range_m = 0.0;                  // slant range
  double wingspan_m = 0.0;
};

// The closest point of approach of an intruder over its truth samples.
struct Cpa {
  core::UtcNs utc_ns = 0;
  double range_m = 0.0;
  // False when the smallest range is at the first or last truth sample: the CPA may lie outside
  // the recording and TTC is then a bound.
  bool inside = false;
};

struct TruthInput {
  std::string name;
  std::vector<EvalFrame> frames;
  std::vector<sequence::OwnshipTruthRow> ownship;
  std::vector<sequence::IntruderTruthRow> intruders;
  std::vector<sequence::VisibilityTruthRow> visibility;    // may be empty
  std::vector<sequence::FlareGhostTruthRow> flare_ghosts;  // may be empty
  std::map<std::string, double> ifov_rad;                  // per camera: 1 / fx [rad/px]
};

class SequenceTruth {
 public:
  // Reads sequence.yaml, the first camera's timestamps and truth/ownship.csv, intruders.csv and,
  // when present, visibility.csv and flare_ghosts.csv. Fails naming the file when the ownship or
  // intruder truth is missing or unreadable.
  static core::Result<SequenceTruth> load(const std::filesystem::path& sequence_dir);
  // From rows in memory (tests). Fails when frames, ownship or intruder rows are missing.
  static core::Result<SequenceTruth> from(TruthInput input);
  // Move-only: the indexes point into the rows it owns.
  SequenceTruth(SequenceTruth&&) = default;
  SequenceTruth& operator=(SequenceTruth&&) = default;
  SequenceTruth(const SequenceTruth&) = delete;
  SequenceTruth& operator=(const SequenceTruth&) = delete;

  const std::string& name() const { return in_.name; }
  const std::vector<EvalFrame>& frames() const { return in_.frames; }
  const std::vector<std::string>& intruder_ids() const { return ids_; }
  // Frame period [s] (median frame spacing).
  double frame_period_s() const { return frame_period_s_; }
  // From the first frame to one period after the last [s].
  double duration_s() const;

  std::optional<core::Geodetic> ownship_at(core::UtcNs t) const;
  std::optional<RelativeTruth> relative(const std::string& id, core::UtcNs t) const;
  Cpa cpa(const std::string& id) const;

  bool has_visibility() const { return !in_.visibility.empty(); }
  // In front of some camera, inside its image and not occluded, in this frame.
  bool in_view(std::int64_t frame_index, const std::string& id) const;
  // The intruders' truth rows of one camera in a frame (empty when none or no visibility truth).
  std::vector<const sequence::VisibilityTruthRow*> visibility(std::int64_t frame_index,
                                                              const std::string& camera) const;
  // The cameras' ghosts in a frame (empty when none or no flare truth).
  std::vector<const sequence::FlareGhostTruthRow*> ghosts(std::int64_t frame_index,
                                                          const std::string& camera) const;
  bool has_flare_truth() const { return !in_.flare_ghosts.empty(); }
  // Pixel angle of a camera; the smallest of all when the camera is unknown [rad/px].
  double ifov_rad(const std::string& camera) const;

 private:
  SequenceTruth() = default;
  TruthInput in_;
  std::vector<std::string> ids_;
  std::map<std::string, std::vector<const sequence::IntruderTruthRow*>> by_id_;  // sorted by time
  std::map<std::pair<std::int64_t, std::string>, bool> in_view_;                 // (frame, id)
  std::map<std::pair<std::int64_t, std::string>, std::vector<const sequence::FlareGhostTruthRow*>>
      ghosts_;  // (frame, camera)
  std::map<std::pair<std::int64_t, std::string>, std::vector<const sequence::VisibilityTruthRow*>>
      visibility_;  // (frame, camera)
  double frame_period_s_ = 0.1;
};

}  // namespace aotrack::eval
