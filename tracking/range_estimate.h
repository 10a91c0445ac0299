#pragma once
// Range and time to collision of a track from one camera: from the apparent size of the target
// and a prior on its real size (a light aircraft's wingspan, configurable), and from the rate
// at which the apparent size grows (tau = theta / theta_dot, the time to contact at a constant
// closing speed; for a near head-on encounter about the time to closest approach), fitted as
// the inverse size, which is linear in time for a constant closing speed.
//
// Each with its standard deviation: the range's from the prior's spread and the size's noise,
// the time to collision's from the fit. No range while the target is smaller than the optics'
// blur (min_size_px: its size then says nothing about its distance), no time to collision
// while the size does not grow significantly. Pure functions; the tracker keeps the history.

#include <deque>
#include <optional>

#include "core/time.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

// One measurement of the track's apparent size: its largest side over the focal length.
struct SizeSample {
  core::UtcNs utc_ns = 0;
  double theta_rad = 0.0;
  double sigma_rad = 0.0;  // size_noise_px / focal length
};

struct RangeEstimate {
  double range_m = 0.0;
  double range_sigma_m = 0.0;
  std::optional<double> ttc_s;
  std::optional<double> ttc_sigma_s;
};

// From the samples (oldest first) of the last window_s before `now`; none without a sample of
// at least min_size_px in that window.
std::optional<RangeEstimate> estimate_range(const std::deque<SizeSample>& samples, core::UtcNs now,
                                            const RangeConfig& config);

// Drops the samples older than window_s before the newest.
void prune_size_samples(std::deque<SizeSample>& samples, const RangeConfig& config);

}  // namespace aotrack::tracking
