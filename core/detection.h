#pragma once
// One detection of a possible aircraft in one frame of one camera: what the detectors produce
// and what fusion and the tracker consume. A plain value; header-only.
//
// Pixels as in core/camera.h: (u, v) with u to the right and v down, (0, 0) the centre of the
// top-left pixel. The ray is in the camera frame (x right, y down, z along the optical axis).
// Grey levels [DN] are those of the 8-bit frame the detector ran on.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace aotrack::core {

// Dark: the object is darker than its local background (an aircraft against a bright sky);
// bright: lighter (a sunlit aircraft, and also lens flares).
enum class Polarity : std::uint8_t { kDark, kBright };

enum class DetectorId : std::uint8_t {
  kMorphological,  // close-minus-open top-hats, sky region only
  kDifferencing,   // ego-motion-compensated frame differencing, sky and terrain
};

constexpr std::string_view polarity_name(Polarity p) {
  return p == Polarity::kDark ? "dark" : "bright";
}
constexpr std::string_view detector_name(DetectorId d) {
  return d == DetectorId::kMorphological ? "morphological" : "differencing";
}

// Axis-aligned pixel box, inclusive of x and y, exclusive of x + width and y + height.
struct PixelBox {
  int x = 0;       // [px]
  int y = 0;       // [px]
  int width = 0;   // [px]
  int height = 0;  // [px]
};

struct Detection {
  Eigen::Vector2i pixel{0, 0};        // pixel of the strongest response [px]
  Eigen::Vector2d centroid_px{0, 0};  // response-weighted sub-pixel centroid [px]
  Eigen::Vector3d ray_cam{0, 0, 1};   // unit ray through the centroid, camera frame
  PixelBox box;                       // bounding box of the blob's pixels [px]
  double size_px = 0.0;               // largest side of the box [px]
  // The object's own extent (detectors/target_extent.h) [px]; 0 when not measured.
  double extent_px = 0.0;
  int area_px = 0;  // pixels above the threshold [px^2]
  // Peak response against the local background [DN]: the top-hat value (the grey-level step to
  // the morphological background) or the frame difference against the registered previous
  // frame. Always >= 0; the sign is in `polarity`.
  double contrast = 0.0;
  double noise_sigma = 0.0;  // robust noise scale of the response where it was found [DN]
  Polarity polarity = Polarity::kDark;
  // Detection strength: peak signal-to-noise ratio, (peak - local noise median) / noise_sigma.
  // Dimensionless, >= 0; comparable between the two detectors only roughly.
  double score = 0.0;
  DetectorId detector = DetectorId::kMorphological;
};

}  // namespace aotrack::core
