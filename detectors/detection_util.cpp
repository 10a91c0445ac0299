#include "detectors/detection_util.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace aotrack::detectors {

std::string check_frame(const cv::Mat& image, const core::CameraModel& camera, const char* name) {
  std::ostringstream e;
  if (image.empty() || image.type() != CV_8UC1) {
    e << name << ": expected a non-empty 8-bit single-channel image";
    return e.str();
  }
  if (const std::string size = core::check_image_size(image.cols, image.rows); !size.empty()) {
    return std::string(name) + ": " + size;
  }
  const core::Intrinsics& k = camera.intrinsics();
  if (k.width != image.cols || k.height != image.rows) {
    e << name << ": image is " << image.cols << "x" << image.rows << " but the camera model is "
      << k.width << "x" << k.height;
  }
  return e.str();
}

std::string check_mask(const cv::Mat& mask, const cv::Mat& image, const char* name) {
  if (mask.empty()) return {};
  std::ostringstream e;
  if (mask.type() != CV_8UC1) {
    e << name << ": expected an 8-bit single-channel mask";
  } else if (mask.size() != image.size()) {
    e << name << ": mask is " << mask.cols << "x" << mask.rows << " but the frame is " << image.cols
      << "x" << image.rows;
  }
  return e.str();
}

core::Detection detection_from_blob(const Blob& b, const core::CameraModel& camera,
                                    core::DetectorId id) {
  core::Detection d;
  d.pixel = {b.peak_x, b.peak_y};
  if (b.sum_w > 0) {
    d.centroid_px = {b.sum_wx / b.sum_w, b.sum_wy / b.sum_w};
  } else {
    d.centroid_px = {static_cast<double>(b.peak_x), static_cast<double>(b.peak_y)};
  }
  const auto ray = camera.pixel_to_ray(d.centroid_px);
  if (ray) {
    d.ray_cam = *ray;
  } else {
    const core::Intrinsics& k = camera.intrinsics();
    d.ray_cam =
        Eigen::Vector3d((d.centroid_px.x() - k.cx) / k.fx, (d.centroid_px.y() - k.cy) / k.fy, 1.0)
            .normalized();
  }
  d.box = b.box;
  d.size_px = std::max(b.box.width, b.box.height);
  d.area_px = b.area_px;
  d.contrast = b.peak;
  d.noise_sigma = b.sigma;
  d.polarity = b.polarity;
  d.score = std::max(0.0, b.score());
  d.detector = id;
  return d;
}

bool in_mask(const cv::Mat& mask, const core::Detection& d) {
  if (mask.empty()) return false;
  auto at = [&mask](int x, int y) {
    return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<std::uint8_t>(y, x) != 0;
  };
  return at(d.pixel.x(), d.pixel.y()) || at(static_cast<int>(std::lround(d.centroid_px.x())),
                                            static_cast<int>(std::lround(d.centroid_px.y())));
}

namespace {

// The histogram of the ring between gap and gap + width px outside the box (valid pixels only);
// the number of pixels counted.
std::uint64_t ring_histogram(const cv::Mat& image, const cv::Mat& valid, const core::PixelBox& box,
                             int gap, int width, std::array<std::uint32_t, 256>& hist) {
  hist.fill(0);
  const cv::Rect inner(box.x - gap, box.y - gap, box.width + 2 * gap, box.height + 2 * gap);
  const cv::Rect outer = cv::Rect(inner.x - width, inner.y - width, inner.width + 2 * width,
                                  inner.height + 2 * width) &
                         cv::Rect(0, 0, image.cols, image.rows);
  std::uint64_t n = 0;
  for (int y = outer.y; y < outer.y + outer.height; ++y) {
    const std::uint8_t* r = image.ptr<std::uint8_t>(y);
    const std::uint8_t* m = valid.empty() ? nullptr : valid.ptr<std::uint8_t>(y);
    const bool row_inside = y >= inner.y && y < inner.y + inner.height;
    for (int x = outer.x; x < outer.x + outer.width; ++x) {
      if (row_inside && x >= inner.x && x < inner.x + inner.width) {
        x = inner.x + inner.width - 1;
        continue;
      }
      if (m != nullptr && m[x] == 0) continue;
      ++hist[r[x]];
      ++n;
    }
  }
  return n;
}

}  // namespace

double ring_spread(const cv::Mat& image, const cv::Mat& valid, const core::PixelBox& box, int gap,
                   int width, std::array<std::uint32_t, 256>& hist) {
  const std::uint64_t n = ring_histogram(image, valid, box, gap, width, hist);
  if (n < 16) return -1.0;
  return (histogram_quantile(hist, n, 0.75) - histogram_quantile(hist, n, 0.25)) / 1.349;
}

double quantile_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window, double q,
                   std::array<std::uint32_t, 256>& hist) {
  hist.fill(0);
  const cv::Rect w = window & cv::Rect(0, 0, image.cols, image.rows);
  std::uint64_t n = 0;
  for (int yy = w.y; yy < w.y + w.height; ++yy) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(yy);
    const std::uint8_t* m = valid.empty() ? nullptr : valid.ptr<std::uint8_t>(yy);
    for (int xx = w.x; xx < w.x + w.width; ++xx) {
      if (m != nullptr && m[xx] == 0) continue;
      ++hist[row[xx]];
      ++n;
    }
  }
  return n == 0 ? -1.0 : histogram_quantile(hist, n, q);
}

int extreme_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window, bool darkest) {
  const cv::Rect w = window & cv::Rect(0, 0, image.cols, image.rows);
  int best = -1;
  for (int yy = w.y; yy < w.y + w.height; ++yy) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(yy);
    const std::uint8_t* m = valid.empty() ? nullptr : valid.ptr<std::uint8_t>(yy);
    for (int xx = w.x; xx < w.x + w.width; ++xx) {
      if (m != nullptr && m[xx] == 0) continue;
      const int v = row[xx];
      if (best < 0 || (darkest ? v < best : v > best)) best = v;
    }
  }
  return best;
}

int local_range(const cv::Mat& image, const cv::Mat& valid, int x, int y, int r) {
  return range_in(image, valid, cv::Rect(x - r, y - r, 2 * r + 1, 2 * r + 1));
}

int range_in(const cv::Mat& image, const cv::Mat& valid, const cv::Rect& window) {
  const cv::Rect w = window & cv::Rect(0, 0, image.cols, image.rows);
  const int x0 = w.x;
  const int x1 = w.x + w.width - 1;
  const int y0 = w.y;
  const int y1 = w.y + w.height - 1;
  int lo = 256;
  int hi = -1;
  for (int yy = y0; yy <= y1; ++yy) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(yy);
    const std::uint8_t* m = valid.empty() ? nullptr : valid.ptr<std::uint8_t>(yy);
    for (int xx = x0; xx <= x1; ++xx) {
      if (m != nullptr && m[xx] == 0) continue;
      lo = std::min(lo, static_cast<int>(row[xx]));
      hi = std::max(hi, static_cast<int>(row[xx]));
    }
  }
  return hi < lo ? 0 : hi - lo;
}

cv::Rect nonzero_rows(const cv::Mat& mask) {
  int first = -1;
  int last = -1;
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    std::uint8_t any = 0;
    for (int x = 0; x < mask.cols; ++x) any |= r[x];
    if (any != 0) {
      if (first < 0) first = y;
      last = y;
    }
  }
  if (first < 0) return {};
  return {0, first, mask.cols, last - first + 1};
}

}  // namespace aotrack::detectors
