#include "detectors/target_extent.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aotrack::detectors {
namespace {

// Buffers reused from one detection to the next (no allocation per detection on the frame path).
struct Scratch {
  std::vector<std::uint8_t> ring, seen;
  std::vector<int> stack;
};

double measure_one(const cv::Mat& image, const core::Detection& d, const ExtentParams& p,
                   Scratch& scratch) {
  std::vector<std::uint8_t>& ring = scratch.ring;
  std::vector<std::uint8_t>& seen = scratch.seen;
  std::vector<int>& stack = scratch.stack;
  const core::PixelBox& b = d.box;
  const int grow = std::max(p.margin_px, static_cast<int>(std::max(b.width, b.height)));
  const int x0 = b.x - grow, y0 = b.y - grow;
  const int x1 = b.x + b.width + grow, y1 = b.y + b.height + grow;  // exclusive
  if (x0 < 0 || y0 < 0 || x1 > image.cols || y1 > image.rows) return 0.0;
  if (x1 - x0 > p.max_side_px || y1 - y0 > p.max_side_px) return 0.0;
  const int w = x1 - x0, h = y1 - y0;
  // The background: the median of the window's border (outside the object by `grow`).
  ring.clear();
  for (int x = x0; x < x1; ++x) {
    ring.push_back(image.at<std::uint8_t>(y0, x));
    ring.push_back(image.at<std::uint8_t>(y1 - 1, x));
  }
  for (int y = y0 + 1; y < y1 - 1; ++y) {
    ring.push_back(image.at<std::uint8_t>(y, x0));
    ring.push_back(image.at<std::uint8_t>(y, x1 - 1));
  }
  const auto mid = ring.begin() + static_cast<long>(ring.size() / 2);
  std::nth_element(ring.begin(), mid, ring.end());
  const int median = *mid;
  const double bg = median;
  // Its noise: the median absolute deviation (in place: the ring is not needed any more), as a
  // Gaussian sigma.
  for (std::uint8_t& v : ring) v = static_cast<std::uint8_t>(std::abs(v - median));
  std::nth_element(ring.begin(), mid, ring.end());
  const double sigma = std::max(0.5, 1.4826 * *mid);
  const double sign = d.polarity == core::Polarity::kDark ? -1.0 : 1.0;
  auto contrast = [&](int x, int y) { return sign * (image.at<std::uint8_t>(y, x) - bg); };
  // The strongest pixel of the detection's own box.
  int px = -1, py = -1;
  double peak = 0.0;
  for (int y = b.y; y < b.y + b.height; ++y) {
    for (int x = b.x; x < b.x + b.width; ++x) {
      if (const double c = contrast(x, y); c > peak) {
        peak = c;
        px = x;
        py = y;
      }
    }
  }
  const double threshold = std::max({p.noise_sigmas * sigma, p.fraction * peak, p.min_contrast_dn});
  if (px < 0 || peak < threshold) return 0.0;
  // 8-connected region from the peak at or above the threshold, inside the window.
  seen.assign(static_cast<std::size_t>(w * h), 0);
  stack.clear();
  stack.push_back((py - y0) * w + (px - x0));
  seen[static_cast<std::size_t>(stack.back())] = 1;
  int minx = px, maxx = px, miny = py, maxy = py;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const int x = x0 + i % w, y = y0 + i / w;
    minx = std::min(minx, x);
    maxx = std::max(maxx, x);
    miny = std::min(miny, y);
    maxy = std::max(maxy, y);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < x0 || ny < y0 || nx >= x1 || ny >= y1) continue;
        const int j = (ny - y0) * w + (nx - x0);
        if (seen[static_cast<std::size_t>(j)] || contrast(nx, ny) < threshold) continue;
        seen[static_cast<std::size_t>(j)] = 1;
        stack.push_back(j);
      }
    }
  }
  // A region reaching the window's border is no longer this object alone (cloud, terrain).
  if (minx == x0 || miny == y0 || maxx == x1 - 1 || maxy == y1 - 1) return 0.0;
  return std::max(maxx - minx + 1, maxy - miny + 1);
}

}  // namespace

void measure_extents(const cv::Mat& image, std::vector<core::Detection>& detections,
                     const ExtentParams& params) {
  if (image.empty() || image.type() != CV_8UC1) return;
  Scratch scratch;
  for (core::Detection& d : detections) d.extent_px = measure_one(image, d, params, scratch);
}

}  // namespace aotrack::detectors
