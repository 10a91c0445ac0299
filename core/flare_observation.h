#pragma once
// What the lens flare stage tells the stages after it about one frame of one camera: the flare
// line through the principal point and the flare mask as discs. flare/ produces it
// (FlareResult::observation()); the tracker reads it (the mask test of its measurements and the
// flare-motion filter) without depending on the flare stage.
//
// Pixels as in core/camera.h; alpha as in the README: [0, pi), counter-clockwise from image +x as
// displayed. Position along the line: c + m (s - c), c the principal point and s the sun's image
// (or, when the sun is not imaged, a point one focal length from c along (cos alpha, -sin alpha)).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace aotrack::core {

// The flare mask as discs (each flare's disc grown by the margin): cheap to test against.
struct FlareMask {
  int width = 0;   // [px]
  int height = 0;  // [px]
  struct Disc {
    Eigen::Vector2d centre_px{0, 0};
    double radius_px = 0.0;  // including the margin
  };
  std::vector<Disc> discs;

  bool contains(const Eigen::Vector2d& uv) const;
  // A blob of this radius centred at uv reaches into a disc.
  bool touches(const Eigen::Vector2d& uv, double radius_px) const;
};

struct FlareObservation {
  double alpha_rad = 0.0;                    // the flare line's angle [0, pi)
  Eigen::Vector2d principal_point_px{0, 0};  // c [px]
  std::optional<Eigen::Vector2d> sun_px;     // the sun's image, when the stage had one
  FlareMask mask;
};

}  // namespace aotrack::core
