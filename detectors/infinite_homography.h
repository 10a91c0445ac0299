#pragma once
// Registration of two frames of one rotating camera by the infinite homography: a point at
// infinity seen in the previous frame at pixel p0 is seen in the current frame at
// p1 ~ H p0 with H = K R K^-1, R mapping previous-camera-frame vectors into the current camera
// frame. Exact for the sky (and the far field); near terrain adds parallax on top.
// Pinhole only: lens distortion is not modelled here (it is small over one frame's motion).

#include <Eigen/Core>
#include <optional>

#include "core/camera.h"
#include "core/rotation.h"

namespace aotrack::detectors {

// R_C1C0 = R_CB R_B1N R_B0N^T R_CB^T from the two attitudes (R_BN: NED -> body) and the mount.
Eigen::Matrix3d camera_rotation_between(const Eigen::Matrix3d& R_CB,
                                        const Eigen::Matrix3d& R_BN_previous,
                                        const Eigen::Matrix3d& R_BN_current);

// H = K R K^-1 (previous pixel -> current pixel), normalised so that H(2, 2) = 1.
Eigen::Matrix3d infinite_homography(const core::CameraModel& camera,
                                    const Eigen::Matrix3d& R_current_previous);

// The inverse of infinite_homography: the rotation R (previous camera frame -> current) nearest
// to K^-1 H K in the Frobenius sense (H's scale removed, the result orthonormalised by SVD), for a
// homography measured from images. nullopt when H is singular or not finite.
std::optional<Eigen::Matrix3d> rotation_from_infinite_homography(const core::CameraModel& camera,
                                                                 const Eigen::Matrix3d& H);

// Applies a homography to a pixel.
Eigen::Vector2d apply_homography(const Eigen::Matrix3d& H, const Eigen::Vector2d& p);

}  // namespace aotrack::detectors
