#pragma once
// Refines the IMU registration of the previous frame to the current one from the images.
//
// The IMU's homography H_imu = K R K^-1 (detectors/infinite_homography.h) is off by the IMU's
// noise and delay, typically a few pixels. The correction is modelled as a small camera rotation
// K dR K^-1 applied after H_imu (3 parameters): what an attitude error does to the image of the
// far field. On a pyramid (cv::pyrDown, 1/2^level):
//   1. optionally, phase correlation at the coarse level (a translation: catches IMU errors of
//      tens of pixels, from which the alignment alone would not converge);
//   2. Gauss-Newton image alignment (inverse compositional, as in Baker & Matthews' Lucas-Kanade
//      framework, of which ECC is the normalised variant) at the coarse and then the fine level,
//      on the strongest-gradient template pixel of each of ~4000 cells (sparse direct
//      alignment): gain and offset normalised over the used pixels, residuals beyond robust_k
//      sigmas ignored (moving objects, parallax), pixels in either frame's flare mask (when
//      given) or outside the previous frame excluded.
// A level is only accepted if the template's gradients over all usable pixels, along the
// weakest direction of the normal matrix, carry more than (1 + min_texture_snr) x the energy
// its noise alone would (the noise's gradient energy measured on the aligned residual of the
// two frames; a clear sky has no texture); its
// result is kept only if its standard error at the frame corners is at most
// max_uncertainty_px, the aligned images correlate at least min_correlation and no point of the
// frame moves more than max_correction_px from H_imu; otherwise `note` says why and H stays at the
// last accepted stage (at worst H_imu). A phase correlation result only stands if the coarse
// alignment started from it is accepted. Levels: the fine level is the one whose width is nearest
// fine_width_px, the coarse level coarse_steps above it. Written for this, not OpenCV's
// findTransformECC, which was an order of magnitude too slow for the frame budget
// (docs/detectors.md).
//
// State: the pyramid of the last current frame is kept with its id, so that when the next
// call's previous frame has that id it is not rebuilt. One FrameRegistration per camera, not
// shared between concurrent callers. Buffers are reused.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "detectors/detector_params.h"
#include "detectors/pool_any.h"

namespace aotrack::detectors {

struct RegistrationResult {
  Eigen::Matrix3d H_imu = Eigen::Matrix3d::Identity();  // previous -> current pixels
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();      // refined
  std::string method = "imu";                           // stages accepted, e.g. "imu+phase+gn4+gn3"
  std::string note;            // why a stage was rejected; empty when none was
  double correlation = 0.0;    // of the aligned images at the last accepted level
  double correction_px = 0.0;  // largest displacement of H against H_imu (corners, centre)
  Eigen::Vector2d phase_shift_px{0.0, 0.0};  // phase correlation's translation, full res [px]
  double phase_response = 0.0;
  double uncertainty_px = 0.0;  // standard error at the corners, last alignment run [px]
  double texture = 0.0;         // weakest-direction gradient energy / noise's, last run
  int iterations = 0;           // Gauss-Newton iterations, all levels
  bool far_only = false;        // the last accepted level used the far field only
  // True when an image alignment level was accepted: H is then measured from the images, and
  // rotation_cov is the covariance of its last accepted level's small-angle rotation about the
  // camera axes (x right, y down, z forward) from the residuals through the Gauss-Newton normal
  // matrix [rad^2]. It counts the noise only (not lens distortion or parallax).
  bool aligned = false;
  Eigen::Matrix3d rotation_cov = Eigen::Matrix3d::Zero();
};

// The two frames refine() aligns (cv::Mat headers, no copies).
struct RegistrationFrames {
  cv::Mat current;
  std::int64_t current_id = -1;
  cv::Mat previous;
  std::int64_t previous_id = -1;
  cv::Mat current_flare;   // empty: none
  cv::Mat previous_flare;  // empty: none
  cv::Mat current_sky;     // empty: none
};

class FrameRegistration {
 public:
  // current, previous: CV_8UC1 of one size. Flare masks: CV_8UC1 of that size or empty. Ids:
  // frame identifiers for the pyramid cache (-1: never reuse). K: the camera matrix (full
  // resolution) in which the correction is a small rotation. current_sky: CV_8UC1 sky mask or
  // empty; with it, each level is aligned on the far field first (sky and far_band_px of
  // terrain below it: near terrain has parallax the rotation model does not hold for), and on
  // the whole frame only when the far field has too little texture.
  RegistrationResult refine(const RegistrationFrames& frames, const Eigen::Matrix3d& H_imu,
                            const Eigen::Matrix3d& K, const RegistrationParams& params);

 private:
  struct Pyramid {
    std::int64_t id = -1;
    cv::Size base;
    int fine = -1;
    int coarse = -1;
    std::vector<cv::Mat> levels;  // index = level; 1..coarse filled, 0 only when fine == 0
  };
  void build(const cv::Mat& image, std::int64_t id, int fine, int coarse, Pyramid& pyr);
  // Phase correlation at `level`: a translation applied after H. False when too weak.
  bool phase(int level, const RegistrationParams& p, Eigen::Matrix3d& H, RegistrationResult& r);
  // Gauss-Newton at `level`; updates H when accepted.
  bool align(int level, const RegistrationParams& p, const cv::Mat& current_flare,
             const cv::Mat& previous_flare, Eigen::Matrix3d& H, RegistrationResult& r);
  enum class Outcome { kAccepted, kNoTexture, kRejected };
  // One Gauss-Newton alignment at a level: on the far field only, or on the whole frame.
  struct LevelInput {
    int level = 0;
    const RegistrationParams& params;
    const cv::Mat& current_flare;
    const cv::Mat& previous_flare;
    bool far_only = false;
  };
  struct LevelGeometry;
  struct Alignment;
  Outcome align_once(const LevelInput& in, Eigen::Matrix3d& H, RegistrationResult& r);
  // Its steps: the template and its usable pixels (t_, i_, tmask_, gradients); the pixels
  // aligned on and the texture test's sums (false: too few usable pixels); the iterations
  // (the reason when they fail); the texture's signal-to-noise ratio after them.
  void prepare_template(const LevelInput& in, const LevelGeometry& g);
  bool select_points(const LevelGeometry& g, Eigen::Matrix3d& A_all, Eigen::Matrix3d& B_all);
  std::optional<std::string> iterate(const LevelGeometry& g, const RegistrationParams& p,
                                     Alignment& a, RegistrationResult& r);
  double texture_snr(const LevelGeometry& g, const Alignment& a, const Eigen::Matrix3d& A_all,
                     const Eigen::Matrix3d& B_all);
  bool accept(const Eigen::Matrix3d& H_new, const RegistrationParams& p, RegistrationResult& r,
              const std::string& stage);

  Pyramid current_;
  Pyramid previous_;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  cv::Mat far_;  // the current call's sky mask (a header, not a copy), or empty
  cv::Mat far_kernel_;
  // Level buffers.
  cv::Mat t_;   // template (current level), CV_32F
  cv::Mat i_;   // previous level, CV_32F
  cv::Mat iw_;  // previous level warped, CV_32F
  cv::Mat gx_;
  cv::Mat gy_;
  cv::Mat lap_;
  // The strongest-gradient template pixel of each cell, with its steepest-descent row.
  struct Point {
    float x = 0, y = 0, t = 0, g2 = 0, sd0 = 0, sd1 = 0, sd2 = 0;
  };
  std::vector<Point> best_;
  std::vector<Point> points_;
  std::vector<float> samples_;
  std::vector<std::uint8_t> pool_row_;
  cv::Mat tmask_;  // CV_8U: template pixels outside the flare masks
  cv::Mat use_;    // CV_8U: and with their source inside the previous level
  cv::Mat pflare_;
  cv::Mat scratch8_;
  cv::Mat window_;
};

// Full-resolution pixel -> pixel of a cv::pyrDown pyramid level (level pixel i sits on full
// pixel 2^level i).
Eigen::Matrix3d level_scale(int level);

}  // namespace aotrack::detectors
