#pragma once
// Detection fusion for one frame (the paper's "detection fusion" step).
//
// 1. Within each camera, detections of both detectors (and fragments of one blob) whose
//    sub-pixel centroids are closer than cluster_radius_px are one object (single linkage).
//    The object's centroid and camera ray are the score-weighted means, its size and contrast
//    the largest, its polarity that of the strongest detection, its score the strongest score
//    of each detector added in quadrature.
// 2. Each object's ray goes into NED through the frame's attitude (R_NB R_BC), with the
//    covariance of tracking/measurement_noise.h.
// 3. Objects of different cameras whose NED rays are closer than cross_camera_radius_mrad are
//    one object seen in the overlap of two fields of view: the strongest view becomes the
//    primary (its ray and covariance are kept), the others are kept as extra views.
// Each view is tested against its camera's flare mask (when the frame has a flare result): it is
// masked when its box (half its size about its centroid) reaches into a disc.
// Step 1 needs no attitude: cluster_detections() is the pipeline's fusion stage, run on each
// frame as soon as both detectors are done; measurements_from_objects() is steps 2 and 3, run
// by the tracker with the image-aided attitude it keeps. fuse_detections() is both.
// Pure functions of their inputs; thread-safe.

#include <Eigen/Core>
#include <vector>

#include "tracking/measurement.h"
#include "tracking/tracker_input.h"
#include "tracking/tracking_config.h"

namespace aotrack::tracking {

struct FusionStats {
  int detections = 0;           // input detections, all cameras
  int rejected_rays = 0;        // detections whose pixel the camera model could not invert
  int camera_objects = 0;       // objects after step 1, all cameras
  int cross_camera_merges = 0;  // objects merged in step 3
};

// Step 1: every camera's detections as objects with camera rays and covariances (fills
// detections, rejected_rays and camera_objects of `stats`).
std::vector<CameraObject> cluster_detections(const std::vector<CameraDetections>& cameras,
                                             const FusionConfig& fusion, const NoiseConfig& noise,
                                             FusionStats* stats = nullptr);

// Steps 2 and 3. R_BN: the frame's attitude (NED -> body); attitude_cov: its covariance about
// the body axes [rad^2] (tracking/measurement_noise.h). Fills cross_camera_merges of `stats`.
std::vector<Measurement> measurements_from_objects(std::vector<CameraObject> objects,
                                                   const std::vector<CameraDetections>& cameras,
                                                   const Eigen::Matrix3d& R_BN,
                                                   const FusionConfig& fusion,
                                                   const Eigen::Matrix3d& attitude_cov,
                                                   FusionStats* stats = nullptr);

// Steps 1 to 3.
std::vector<Measurement> fuse_detections(const std::vector<CameraDetections>& cameras,
                                         const Eigen::Matrix3d& R_BN, const FusionConfig& fusion,
                                         const NoiseConfig& noise,
                                         const Eigen::Matrix3d& attitude_cov,
                                         FusionStats* stats = nullptr);

}  // namespace aotrack::tracking
