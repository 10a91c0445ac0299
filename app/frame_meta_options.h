#pragma once
// The one-frame meta options shared by `aotrack flare` and `aotrack detect`: the frame's time,
// position and attitude (--utc --lat --lon --alt --roll --pitch --yaw), all or none.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/geodesy.h"
#include "core/result.h"
#include "core/time.h"

namespace aotrack::app {

struct FrameMetaOptions {
  std::string utc;
  std::optional<double> lat_deg, lon_deg, alt_m, roll_deg, pitch_deg, yaw_deg;
};

// The parsed meta of one frame.
struct FrameMeta {
  core::UtcNs utc;
  core::Geodetic position;  // altitude above the ellipsoid [m]
  double lat_deg = 0, lon_deg = 0, alt_m = 0;
  Eigen::Matrix3d R_BN;  // NED -> body, from the ZYX Euler angles
};

// Registers the seven options on cmd, with their ranges.
void add_frame_meta_options(CLI::App* cmd, FrameMetaOptions& o);

// nullopt when none of the options was given; an error naming the options when only some were,
// or naming --utc when the time does not parse.
core::Result<std::optional<FrameMeta>> parse_frame_meta(const CLI::App& cmd,
                                                        const FrameMetaOptions& o);

}  // namespace aotrack::app
