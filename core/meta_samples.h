#pragma once
// The meta samples of a recorded or live flight: GPS (nav) and attitude at their own rates, and
// the frame timestamps. Internal units: radians, metres, m/s, rad/s; the CSV files use degrees.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "core/geodesy.h"
#include "core/rotation.h"
#include "core/time.h"

namespace aotrack::core {

// What nav altitudes are measured from: the WGS84 ellipsoid or mean sea level (the geoid).
enum class AltitudeReference { kEllipsoid, kMsl };
const char* to_string(AltitudeReference r);  // "ellipsoid" | "msl"

// GNSS fix quality as PX4/u-blox number it: 0-1 no fix, 2 2D, 3 3D, 4 3D + SBAS/DGPS,
// 5 RTK float, 6 RTK fixed, 8 extrapolated. Other values are kept as given.
using FixType = int;
constexpr FixType kFixNone = 0;
constexpr FixType kFix2D = 2;
constexpr FixType kFix3D = 3;
constexpr FixType kFixDgps = 4;
constexpr FixType kFixRtkFloat = 5;
constexpr FixType kFixRtkFixed = 6;

// One GPS sample. position.alt_m is relative to the source's declared AltitudeReference.
struct NavSample {
  UtcNs utc_ns = 0;
  Geodetic position;                           // lat, lon [rad], alt [m]
  std::optional<Eigen::Vector3d> vel_ned_mps;  // north, east, down [m/s]
  std::optional<FixType> fix;
};

// One attitude sample: the rotation from NED into the body frame (x forward, y right, z down),
// yaw = true heading.
struct AttitudeSample {
  UtcNs utc_ns = 0;
  Eigen::Quaterniond q_BN = Eigen::Quaterniond::Identity();  // q * v_ned = v_body
  std::optional<Eigen::Vector3d> body_rates_rps;             // p, q, r about body x, y, z [rad/s]

  EulerZYX euler() const { return euler_from_q_BN(q_BN); }
  static AttitudeSample from_euler(UtcNs t, const EulerZYX& e) {
    return AttitudeSample{t, q_BN_from_euler(e), std::nullopt};
  }
};

// One row of a camera's timestamps.csv.
struct FrameTimestamp {
  std::int64_t frame_index = 0;  // >= 0, strictly increasing within a camera
  UtcNs utc_ns = 0;              // mid-exposure
  std::string file;              // image file relative to the frames folder; empty = from pattern
  int line = 0;                  // its line in timestamps.csv; 0 when not read from a file
};

}  // namespace aotrack::core
