#pragma once
// The frame renderer: one camera image of the scene at one instant, with the truth that belongs
// to it. Per pixel, in linear radiance (1.0 = full scale at gain 1): sky (air light by elevation
// and angle to the sun), terrain (ray cast with earth curvature, sun shading, procedural
// texture), aerial perspective, a drifting cloud layer, the sun disk, intruder silhouettes
// (anti-aliased, motion-blurred, hazed, depth-tested against terrain and cloud), then the lens:
// bloom, starburst and ghosts, then the sensor: exposure drift, vignetting, shot and read noise,
// gamma, 8/16-bit quantisation.
//
// Determinism: every pixel is a pure function of the scene, the seed, the frame index, the
// camera index and its coordinates (counter-based hash noise), and rows are independent, so the
// output is bit-identical for any thread count.
// Threading: render() runs a tbb::parallel_for over rows inside the calling thread's arena; the
// Renderer itself is immutable and may be shared.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/camera.h"
#include "sequence/sequence.h"
#include "sim/aircraft_shape.h"
#include "sim/flare_layout.h"
#include "sim/prepared_camera.h"
#include "sim/render_terrain.h"
#include "sim/scenario.h"

namespace aotrack::sim {

constexpr int kBlurSamples = 8;  // time samples across the exposure

struct AircraftInFrame {
  std::string id;
  const AircraftShape* shape = nullptr;  // owned by the caller, outlives render()
  Intruder::Appearance appearance = Intruder::Appearance::kDark;
  double wingspan_m = 0.0;
  Eigen::Vector3d centre_ecef{0, 0, 0};                  // at mid-exposure
  std::array<Eigen::Vector3d, kBlurSamples> pos_ecef{};  // evenly over the exposure
  Eigen::Matrix3d R_EB = Eigen::Matrix3d::Identity();
};

struct FrameInput {
  std::int64_t frame_index = 0;
  double t_s = 0.0;                                    // scenario time of mid-exposure
  Eigen::Vector3d ownship_ecef{0, 0, 0};               // camera centre (lever arms neglected)
  Eigen::Matrix3d R_NE = Eigen::Matrix3d::Identity();  // ECEF -> NED at the ownship
  Eigen::Matrix3d R_BN = Eigen::Matrix3d::Identity();  // true attitude
  Eigen::Vector3d sun_ned{1, 0, 0};                    // unit, toward the sun, NED at the ownship
  std::vector<AircraftInFrame> aircraft;
};

struct AircraftTruth {
  std::string id;
  Eigen::Vector2d pixel{0, 0};  // projection of the centre at mid-exposure (distorted)
  bool in_front = false;
  bool in_view = false;
  bool occluded = false;  // behind terrain or an opaque part of the cloud layer
  double range_m = 0.0;
  double wingspan_px = 0.0;
};

struct RenderedFrame {
  cv::Mat image;     // CV_8UC1 or CV_16UC1
  cv::Mat sky_mask;  // CV_8UC1, 255 = sky (no terrain hit; clouds count as sky); empty if off
  FlareLayout flare;
  // 1 - the cloud opacity toward the sun: the sun disk, glare and ghosts are scaled by it.
  double sun_visible = 1.0;
  std::vector<AircraftTruth> aircraft;
};

class Renderer {
 public:
  Renderer(const Environment& env, const SensorModel& sensor, const RenderTerrain& terrain,
           std::uint64_t seed);

  RenderedFrame render(const FrameInput& in, const PreparedCamera& cam, int camera_index,
                       bool want_sky_mask) const;

 private:
  Environment env_;
  SensorModel sensor_;
  const RenderTerrain& terrain_;
  std::uint64_t seed_;
  std::vector<std::uint8_t> lut8_;  // linear 16-bit -> gamma 8-bit
};

}  // namespace aotrack::sim
