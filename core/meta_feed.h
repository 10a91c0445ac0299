#pragma once
// The meta feed: nav (GPS) and attitude at a frame's timestamp, interpolated from samples at
// their own rates. Nav is interpolated linearly (latitude, longitude, altitude, velocity;
// longitude across the antimeridian by the short way), attitude by shortest-arc SLERP
// (core::slerp), so a yaw going 179 -> -179 deg passes through 180, not 0.
//
// Validity, flagged per frame so the flare stage can fall back to its image-only direction:
//   - the bracketing samples are farther apart than max_gap -> invalid, kNavGap / kAttitudeGap;
//   - the time lies before the first or after the last sample -> invalid, k*BeforeStart /
//     k*AfterEnd (no extrapolation), unless it is within edge_tolerance of the end sample, in
//     which case that sample is held;
//   - no samples at all -> invalid, kNoNav / kNoAttitude.
// A time equal to a sample's time gives that sample exactly.
//
// Samples are pushed in any order (a file or a live input): they are kept sorted by time. A
// sample with the same timestamp as one already held is dropped and counted (the first wins);
// a sample older than the newest one is inserted in place and counted as out of order. The
// feed does not know where samples come from.
//
// Threading: not thread-safe. The daemon's live input and its stages share one feed behind
// their own lock, or give each consumer its own copy.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/meta_samples.h"
#include "core/time.h"

namespace aotrack::core {

// Bit flags of FrameMeta::flags.
enum MetaFlag : std::uint32_t {
  kMetaOk = 0,
  kNavGap = 1u << 0,
  kNavBeforeStart = 1u << 1,
  kNavAfterEnd = 1u << 2,
  kNoNav = 1u << 3,
  kAttitudeGap = 1u << 4,
  kAttitudeBeforeStart = 1u << 5,
  kAttitudeAfterEnd = 1u << 6,
  kNoAttitude = 1u << 7,
};

// "nav_gap|attitude_after_end" etc.; "ok" for 0.
std::string meta_flags_to_string(std::uint32_t flags);

struct MetaFeedOptions {
  std::int64_t nav_max_gap_ns = 2 * kNsPerSecond;
  std::int64_t attitude_max_gap_ns = kNsPerSecond;
  std::int64_t edge_tolerance_ns = 0;  // hold the first/last sample this close outside the span
  AltitudeReference altitude_reference = AltitudeReference::kEllipsoid;  // of the nav samples
};

// The meta at one instant.
struct FrameMeta {
  UtcNs utc_ns = 0;
  bool nav_valid = false;
  bool attitude_valid = false;
  std::uint32_t flags = kMetaOk;
  // Valid when nav_valid.
  Geodetic position;
  AltitudeReference altitude_reference = AltitudeReference::kEllipsoid;
  std::optional<Eigen::Vector3d> vel_ned_mps;  // when both bracketing samples have it
  std::optional<FixType> fix;                  // the worse of the bracketing samples
  // Valid when attitude_valid.
  Eigen::Quaterniond q_BN = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Vector3d> body_rates_rps;  // linearly interpolated when both have them
  // Time between the bracketing samples (0 on an exact hit or a held edge sample) [ns].
  std::int64_t nav_interval_ns = 0;
  std::int64_t attitude_interval_ns = 0;

  bool valid() const { return nav_valid && attitude_valid; }
  EulerZYX attitude() const { return euler_from_q_BN(q_BN); }
};

struct MetaFeedStats {
  std::int64_t nav_samples = 0;
  std::int64_t attitude_samples = 0;
  std::int64_t nav_duplicates = 0;  // dropped: same timestamp as one held
  std::int64_t attitude_duplicates = 0;
  std::int64_t nav_out_of_order = 0;  // older than the newest held, inserted in place
  std::int64_t attitude_out_of_order = 0;
  std::int64_t nav_rejected = 0;  // non-finite or out-of-range values
  std::int64_t attitude_rejected = 0;
};

enum class PushResult { kAccepted, kOutOfOrder, kDuplicate, kRejected };

class MetaFeed {
 public:
  explicit MetaFeed(const MetaFeedOptions& options = {});

  // Adds a sample. kOutOfOrder samples are still used; kDuplicate and kRejected (not finite,
  // latitude outside +-90 deg, a fix below 2D, a zero quaternion) are not.
  PushResult push_nav(const NavSample& s);
  PushResult push_attitude(const AttitudeSample& s);

  // The meta at time t.
  FrameMeta at(UtcNs t) const;

  // Forgets samples older than t except the last one before t (a live feed's memory bound).
  void drop_before(UtcNs t);

  const MetaFeedOptions& options() const { return options_; }
  const MetaFeedStats& stats() const { return stats_; }
  std::optional<UtcNs> nav_first() const;
  std::optional<UtcNs> nav_last() const;
  std::optional<UtcNs> attitude_first() const;
  std::optional<UtcNs> attitude_last() const;
  const std::vector<NavSample>& nav() const { return nav_; }
  const std::vector<AttitudeSample>& attitude() const { return att_; }

 private:
  MetaFeedOptions options_;
  MetaFeedStats stats_;
  std::vector<NavSample> nav_;       // sorted by utc_ns, unique
  std::vector<AttitudeSample> att_;  // sorted by utc_ns, unique
};

}  // namespace aotrack::core
