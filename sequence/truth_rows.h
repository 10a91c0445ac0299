#pragma once
// Ground-truth rows of a sequence's truth/ folder, written by the simulator or made from
// ADS-B/FLARM recordings. Units inside: radians, metres, pixels; the CSV files use degrees.
// Pixels follow core/camera.h: (u, v), u right, v down, (0, 0) the centre of the top-left pixel.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "core/geodesy.h"
#include "core/rotation.h"
#include "core/time.h"

namespace aotrack::sequence {

// truth/ownship.csv: the true pose (altitude above the WGS84 ellipsoid).
struct OwnshipTruthRow {
  core::UtcNs utc_ns = 0;
  core::Geodetic position;
  core::EulerZYX attitude;  // R_BN of the true body frame, yaw = true heading [rad]
  std::optional<Eigen::Vector3d> vel_ned_mps;
};

// truth/intruders.csv: one row per intruder per sample time (altitude above the ellipsoid).
struct IntruderTruthRow {
  core::UtcNs utc_ns = 0;
  std::string id;  // any text without commas preferred, e.g. "A", "4B1A2C" (ICAO hex)
  core::Geodetic position;
  double wingspan_m = 0.0;
  std::optional<Eigen::Vector3d> vel_ned_mps;
};

// truth/flare.csv: one row per frame and camera.
struct FlareTruthRow {
  std::int64_t frame_index = 0;
  std::string camera;
  core::UtcNs utc_ns = 0;
  double alpha_true_rad = 0.0;            // [0, pi): the flare line of the true sun direction
  double sun_off_axis_rad = 0.0;          // angle between the optical axis and the sun
  bool sun_in_image = false;              // the sun's image point lies inside the image
  std::optional<Eigen::Vector2d> sun_px;  // the sun's image point (may be outside); none behind
  int ghost_count = 0;                    // rows of this frame and camera in flare_ghosts.csv
  // 1 - the opacity of cloud between the camera and the sun [0, 1]: the sun disk, the glare and
  // every ghost are scaled by it (0: the sun is hidden and makes no flare). Absent in older files.
  std::optional<double> sun_visible;
};

// truth/flare_ghosts.csv: one row per ghost per frame and camera.
struct FlareGhostTruthRow {
  std::int64_t frame_index = 0;
  std::string camera;
  int ghost = 0;  // index of the ghost in the lens model
  Eigen::Vector2d centre_px{0, 0};
  double radius_px = 0.0;
  std::optional<double> magnification;  // m_k: centre = c + m_k (s - c) before decentring
  std::optional<double> intensity;      // peak added intensity, relative to full scale [0, 1]
};

// truth/visibility.csv: one row per frame, camera and intruder.
struct VisibilityTruthRow {
  std::int64_t frame_index = 0;
  std::string camera;
  core::UtcNs utc_ns = 0;
  std::string intruder_id;
  Eigen::Vector2d pixel{0, 0};        // true projected centre (meaningless when behind the camera)
  bool in_view = false;               // in front of the camera and inside the image
  double range_m = 0.0;               // slant range from the ownship
  std::optional<bool> occluded;       // hidden behind terrain or cloud
  std::optional<double> wingspan_px;  // apparent wingspan in the image
};

}  // namespace aotrack::sequence
