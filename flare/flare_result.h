#pragma once
// What the lens flare stage produces for one frame of one camera: the flare direction alpha,
// how it was found, the candidates it looked at, the flares it declared, and the mask the
// detectors and the tracker use to drop detections on flares.
//
// Pixels as in core/camera.h (u right, v down, (0, 0) the centre of the top-left pixel). alpha
// as in the README: [0, pi), counter-clockwise from image +x as displayed, through the principal
// point. Position along the line: a point p on the line is c + m (s - c), c the principal point
// and s the sun's image (or, when the sun is not imaged, a reference point one focal length from
// c along (cos alpha, -sin alpha)); m > 0 on the sun's side.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "core/flare_observation.h"

namespace aotrack::flare {

enum class FlareMethod {
  kSun,         // alpha from the sun position, the frame's pose and the camera mount
  kSunInFrame,  // no usable meta; the sun is a large saturated blob in the image: its line
  kImage,       // no usable meta, no sun blob: the image-only sweep over alpha
};
std::string_view method_name(FlareMethod m);

// Why a connected component in the window is not a flare candidate.
enum class RejectReason {
  kNone,       // a candidate
  kTooSmall,   // below min_area (noise the opening left)
  kBlooming,   // larger than max_area, or next to such an area
  kSunDisk,    // the sun's own saturated disk or its immediate halo
  kElongated,  // a streak (star spike, horizon, glint line)
  kClutter,    // one of a dense cluster (sun glint on water, texture): ghosts lie apart
  kOffLine,    // farther than accept_distance from the final line
};
std::string_view reject_name(RejectReason r);

// One connected component found in the lens flare window.
struct FlareCandidate {
  Eigen::Vector2d centre_px{0, 0};  // intensity-weighted centroid [px]
  double area_px = 0.0;             // pixel count after the opening [px^2]
  double radius_px = 0.0;           // 2 sqrt(lambda_max): a uniform disc's radius [px]
  // Radius about centre_px of a disc that covers the whole ghost when an edge of the threshold
  // cut it along a chord (a ghost straddling the horizon, or at the bright haze over it: the
  // kept part's centroid lies tens of px from the ghost's centre); radius_px for a whole disc.
  double mask_radius_px = 0.0;
  // Centre, radius and mask radius are those of the circle fitted to its rim (GhostRimFitter),
  // not its moments'.
  bool rim_fitted = false;
  double elongation = 1.0;  // sqrt(lambda_max / lambda_min) of the second moments
  double contrast = 0.0;    // mean grey level above the local threshold mean
  double weight = 0.0;      // weight in the line fit and the sweep
  double offset_px = 0.0;   // signed perpendicular distance to the line [px]
  double m = 0.0;           // position along the line, see the header comment
  int window_edges = 0;     // how many of the window's two edges it reaches (0..2; 0
                            // for the image path's whole-image components)
  RejectReason reject = RejectReason::kNone;
};

// A declared flare.
struct Flare {
  Eigen::Vector2d centre_px{0, 0};  // [px]
  double radius_px = 0.0;           // [px], without the mask margin
  double mask_radius_px = 0.0;      // radius_px + the candidate's reach beyond it [px], no margin
  double m = 0.0;                   // position along the line (c + m (s - c))
  double confidence = 0.0;          // [0, 1]: grows with the frames it was seen consistently
  int track_id = -1;                // id in the verifier; -1 when declared from one frame
  int frames_seen = 1;              // frames it was associated in, including this one
  double line_motion_px = 0.0;      // how far the moving line carried it while tracked [px]
  // Not found in this frame (a faint ghost drops below the threshold now and then): declared at
  // the position its line predicts, for up to FlareConfig::verify_max_missed frames (longer for
  // one seen in many frames: verify_hold_frames).
  int missed_frames = 0;
};

// The flare mask as discs (core/flare_observation.h).
using FlareMask = core::FlareMask;
// out becomes CV_8UC1 mask.width x mask.height: 255 inside a disc, 0 elsewhere (no allocation
// when out is already that size).
void render_flare_mask(const FlareMask& mask, cv::Mat& out);

struct FlareResult {
  double alpha_rad = 0.0;          // final flare direction [0, pi)
  double alpha_initial_rad = 0.0;  // where the refinement started
  FlareMethod method = FlareMethod::kImage;
  bool converged = false;  // the last update was below alpha_threshold within max_iterations
  int iterations = 0;      // window / candidates / fit passes run (of the kept refinement)
  bool widened = false;    // the sun path's line came from the sweep about the prediction
  // Sun path: the sun's disk was found near its predicted image (FlareConfig::sun_snap_deg); the
  // line started from the observed sun, and sun_px is the observed one.
  bool sun_observed = false;
  // false: the sun path found the sun too far outside the field of view to make flares
  // (FlareConfig::max_sun_outside_fov_deg): nothing searched, no flares, an empty mask.
  // Also false on the image path when the frame shows no light source
  // (FlareConfig::image_needs_light_source; no_light_source is then true).
  bool searched = true;
  bool no_light_source = false;
  std::optional<double> sun_outside_fov_deg;  // sun path: how far outside the field of view
  double window_width_px = 0.0;               // w used for this image size [px]
  Eigen::Vector2d principal_point_px{0, 0};   // c [px]
  std::optional<Eigen::Vector2d> sun_px;      // the sun's image (predicted or the blob's centre)
  double sun_radius_px = 0.0;                 // radius of the sun blob, when one was measured
  std::vector<FlareCandidate> candidates;     // last pass's components, with reject reasons
  std::vector<Flare> flares;                  // declared flares
  FlareMask mask;

  // The line and the mask, for the stages after this one.
  core::FlareObservation observation() const;
};

}  // namespace aotrack::flare
