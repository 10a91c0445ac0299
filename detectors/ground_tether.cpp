#include "detectors/ground_tether.h"

#include <algorithm>
#include <cmath>

namespace aotrack::detectors {

bool tethered_to_ground(const cv::Mat& image, const cv::Mat& sky, const core::Detection& d,
                        const TetherParams& p) {
  if (sky.empty() || image.empty()) return false;
  const int cx = static_cast<int>(std::lround(d.centroid_px.x()));
  const int half = std::max(2, d.box.width / 2);
  const int x0 = cx - half, x1 = cx + half;
  const int lx0 = x0 - 12, lx1 = x0 - 6, rx0 = x1 + 6, rx1 = x1 + 12;
  if (lx0 < 0 || rx1 >= image.cols || cx < 0 || cx >= image.cols) return false;
  const int top = std::clamp(d.box.y + d.box.height, 0, image.rows);
  // The ground: the first row below the box where the sky mask ends in the centre column.
  int ground = -1;
  for (int y = top; y < image.rows && y <= top + p.max_drop_px; ++y) {
    if (sky.at<std::uint8_t>(y, cx) == 0) {
      ground = y;
      break;
    }
  }
  if (ground < 0) return false;
  int rows = 0, joined = 0;
  for (int y = top; y < ground; ++y) {
    const std::uint8_t* r = image.ptr<std::uint8_t>(y);
    double side = 0.0;
    for (int x = lx0; x <= lx1; ++x) side += r[x];
    for (int x = rx0; x <= rx1; ++x) side += r[x];
    side /= static_cast<double>((lx1 - lx0 + 1) + (rx1 - rx0 + 1));
    double step = 0.0;
    for (int x = x0; x <= x1; ++x) step = std::max(step, std::abs(r[x] - side));
    ++rows;
    joined += step >= p.min_step_dn;
  }
  // A detection sitting on the ground (no rows between) is the ground's business, not this test's.
  return rows > 0 && joined >= p.min_fraction * rows;
}

}  // namespace aotrack::detectors
