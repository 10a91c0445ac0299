#pragma once
// Geometry shared by the false-track filters: the distant-object hypothesis (one fixed NED
// direction seen through each frame's attitude) and its image-space residual. Pure functions.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/camera.h"
#include "tracking/track.h"

namespace aotrack::tracking {

// The pixel of NED direction d in a camera whose NED -> camera rotation is R_CN; nullopt when d
// is behind the camera.
std::optional<Eigen::Vector2d> project_ned(const core::CameraModel& camera,
                                           const Eigen::Matrix3d& R_CN, const Eigen::Vector3d& d);

// Normalised mean of the records' NED rays.
Eigen::Vector3d mean_ray(const std::vector<const HitRecord*>& hits);

// Where a fixed NED direction (the mean ray) would have been imaged in each record's frame;
// nullopt when it is behind the camera in any of them. Same order as `hits`.
std::optional<std::vector<Eigen::Vector2d>> world_fixed_pixels(
    const std::vector<const HitRecord*>& hits, const core::CameraModel& camera);

// RMS distance between two equally long pixel lists [px].
double rms_distance(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

}  // namespace aotrack::tracking
