#pragma once
// The sky mask of one camera: each pixel marked sky, terrain, or margin (within margin_rad of
// the sky boundary), from a horizon profile, the camera model (with its R_CB) and the attitude.
//
// A pixel's ray d_N = R_BN^T R_CB^T (x, y, 1) (x, y: undistorted normalised coordinates) has
// azimuth az and elevation el in the observer's NED frame; with b(az) the profile's sky
// boundary (HorizonProfile::boundary_at: the DTM horizon, or the ellipsoid's where higher):
//   sky      el >  b(az) + margin
//   terrain  el <  b(az) - margin
//   margin   otherwise.
// The morphological detector runs on sky only; the margin band absorbs the horizon's sampling
// error, horizon re-use between recomputations, and attitude error.
//
// Method: camera rays are tabulated at construction on a grid of cell_px cells (undistortion
// done once; the grid is refined until interpolating a cell's corner rays reproduces every
// cell centre within max_interp_error_px). Per frame the corner rays are rotated into NED, and
// each cell whose whole elevation range lies clear of the boundary's range over the cell's
// azimuths (plus a bound on the interior excess) is filled at once; cells that straddle a band
// edge are split in four recursively (rays interpolated bilinearly between the cell's corners,
// exact for a pinhole) down to 4 x 4 blocks, which are evaluated pixel by pixel (arctangent to
// 1.2e-5 rad); so are blocks near the zenith or nadir.
//
// Threading: compute() reuses scratch buffers owned by the masker: one masker per thread (or
// per camera stage). No allocation per frame once the mask has its size.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/angles.h"
#include "core/camera.h"
#include "core/result.h"
#include "terrain/horizon.h"

namespace aotrack::terrain {

// Mask values (CV_8UC1).
constexpr std::uint8_t kMaskTerrain = 0;
constexpr std::uint8_t kMaskMargin = 128;
constexpr std::uint8_t kMaskSky = 255;

struct SkyMaskOptions {
  double margin_rad = core::deg2rad(0.5);  // half-width of the margin band [rad]
  int cell_px = 16;                        // coarse grid cell edge [px], 2..256
  double max_interp_error_px = 0.1;        // refine the grid until below this [px]
  std::string validate() const;            // every violated constraint, named; empty when valid
};

struct SkyMaskStats {
  bool from_ellipsoid = false;  // no DTM: the ellipsoid's horizon was used
  double sky_fraction = 0.0;
  double margin_fraction = 0.0;
  double terrain_fraction = 0.0;
  std::size_t exact_pixels = 0;  // pixels classified one by one
  std::size_t partial_rays = 0;  // horizon rays without full DTM coverage (of all rays)
};

class SkyMasker {
 public:
  static core::Result<SkyMasker> create(const core::CameraModel& camera,
                                        const SkyMaskOptions& options = {});

  // Writes the mask into `mask` (CV_8UC1, the camera's size; reallocated only when it differs).
  // R_BN: attitude (NED -> body). The camera's R_CB comes from the camera model.
  SkyMaskStats compute(const HorizonProfile& horizon, const Eigen::Matrix3d& R_BN, cv::Mat& mask);

  int cell_px() const { return cell_; }
  double interpolation_error_px() const { return interp_error_px_; }
  const core::CameraModel& camera() const { return camera_; }

 private:
  SkyMasker() = default;
  core::CameraModel camera_;
  SkyMaskOptions options_;
  int cell_ = 16;
  int nx_ = 0, ny_ = 0;              // grid nodes
  std::vector<int> us_, vs_;         // node pixel columns / rows
  std::vector<Eigen::Vector2d> xy_;  // undistorted normalised coordinates at nodes
  std::vector<std::uint8_t> node_ok_;
  double interp_error_px_ = 0.0;
  double cell_angle2_ = 0.0;  // largest squared cell diagonal [rad^2]
  // Per-frame scratch.
  std::vector<Eigen::Vector3d> ned_;
  std::vector<double> az_, el_;
  std::vector<double> boundary_;
  std::vector<int> cell_labels_;
};

// atan2 to within 1e-5 rad (Abramowitz & Stegun 4.4.49 on the reduced argument); exact signs
// and quadrants. For the per-pixel work of the sky mask.
double fast_atan2(double y, double x);

}  // namespace aotrack::terrain
