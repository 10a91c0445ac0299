#pragma once
// The lens flare window of the paper's eq. (1): the band of width w about the line through the
// principal point c at angle alpha, clipped to the image; and its pixels copied into a compact
// "strip" image so that only those pixels are processed.
//
// Geometry (pixels as in core/camera.h, alpha as in the README): the line's unit direction is
// d = (cos alpha, -sin alpha), its unit normal n = (sin alpha, cos alpha); a pixel p is in the
// window when |n . (p - c)| <= w / 2, which is eq. (1) with r = n . (p - c).
//
// The strip is a shear of the image, not a resampling. Its columns walk along the line and its
// rows across it (wide and short, which OpenCV's filters run fastest on). For a steep line
// (|sin alpha| >= |cos alpha|) strip column i is image row first + i and strip row j is image
// column offset[i] + j; for a flat line strip column i is image column first + i and strip row j
// is image row offset[i] + j. Each strip pixel is an image pixel (no interpolation), neighbours
// stay neighbours (adjacent columns shift by at most one row), and only the window's pixels are
// read (for a flat line, every image row they span within each block of 64 columns).
// Strip pixels outside the image repeat the nearest in-image pixel of their column and are 0 in
// valid().

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "flare/scratch_buffer.h"

namespace aotrack::flare {

struct FlareWindow {
  double alpha_rad = 0.0;   // [0, pi)
  Eigen::Vector2d c{0, 0};  // principal point [px]
  double width_px = 120.0;  // w [px]
  int image_width = 0;      // [px]
  int image_height = 0;     // [px]

  Eigen::Vector2d dir() const;     // (cos alpha, -sin alpha)
  Eigen::Vector2d normal() const;  // (sin alpha, cos alpha)
  double offset(const Eigen::Vector2d& p) const { return normal().dot(p - c); }  // r [px]
  double along(const Eigen::Vector2d& p) const { return dir().dot(p - c); }      // [px]
  bool contains(const Eigen::Vector2d& p) const;
  // The smallest pixel rectangle holding the window's part of the image; empty when it misses.
  cv::Rect bounding_box() const;
};

// How the pixels of a thresholded region map to image pixels: region pixel (row r, column c)
// has region coordinates (x, y) = (c, r + col_shift[c]) (col_shift null: 0), and image pixel
// scale * (swap ? (y, x) : (x, y)) + offset.
struct RegionMap {
  const int* col_shift = nullptr;
  bool swap = false;
  double scale = 1.0;
  Eigen::Vector2d offset{0, 0};
  Eigen::Vector2d to_image(double x, double y) const {
    return scale * (swap ? Eigen::Vector2d(y, x) : Eigen::Vector2d(x, y)) + offset;
  }
};

class WindowStrip {
 public:
  // Copies the window's pixels of `image` (CV_8UC1, image_width x image_height of `win`) into the
  // strip, reusing its buffers. Afterwards cols() is 0 when the window misses the image.
  void extract(const cv::Mat& image, const FlareWindow& win);

  // CV_8UC1, rows() x cols(); a view into reused memory, valid until the next extract().
  const cv::Mat& pixels() const { return pixels_.view(); }
  const cv::Mat& valid() const { return valid_.view(); }  // CV_8UC1: 255 in the image, else 0
  int rows() const { return pixels_.view().rows; }        // across the line
  int cols() const { return pixels_.view().cols; }        // along the line
  bool steep() const { return steep_; }
  // Number of valid (in-image) strip pixels.
  long valid_count() const;
  // The strip as a region for CandidateExtractor.
  RegionMap region_map() const;

  // Image pixel of strip pixel (row, col).
  Eigen::Vector2d to_image(int row, int col) const {
    const int along = first_ + col;
    const int across = offset_[static_cast<std::size_t>(col)] + row;
    return steep_ ? Eigen::Vector2d(across, along) : Eigen::Vector2d(along, across);
  }

 private:
  ScratchBuffer pixels_, valid_, tall_, flat_block_;
  bool steep_ = true;
  int first_ = 0;             // image row (steep) or column (flat) of strip column 0
  std::vector<int> offset_;   // per strip column: image column (steep) or row of strip row 0
  std::vector<int> lo_, hi_;  // per strip column: valid strip rows [lo, hi)
};

}  // namespace aotrack::flare
