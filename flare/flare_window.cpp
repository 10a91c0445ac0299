#include "flare/flare_window.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace aotrack::flare {

Eigen::Vector2d FlareWindow::dir() const { return {std::cos(alpha_rad), -std::sin(alpha_rad)}; }

Eigen::Vector2d FlareWindow::normal() const { return {std::sin(alpha_rad), std::cos(alpha_rad)}; }

bool FlareWindow::contains(const Eigen::Vector2d& p) const {
  return p.x() > -0.5 && p.y() > -0.5 && p.x() < image_width - 0.5 && p.y() < image_height - 0.5 &&
         std::abs(offset(p)) <= 0.5 * width_px;
}

cv::Rect FlareWindow::bounding_box() const {
  // The window's part of the image is convex: its vertices are the image corners inside the
  // band and the points where the band's two edges cross the image's borders.
  const double x1 = image_width - 0.5;
  const double y1 = image_height - 0.5;
  const Eigen::Vector2d n = normal();
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  const auto add = [&](const Eigen::Vector2d& p) {
    lo_x = std::min(lo_x, p.x());
    hi_x = std::max(hi_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_y = std::max(hi_y, p.y());
  };
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(x1, -0.5),
                                   Eigen::Vector2d(-0.5, y1), Eigen::Vector2d(x1, y1)}) {
    if (std::abs(offset(q)) <= 0.5 * width_px) add(q);
  }
  for (const double r : {-0.5 * width_px, 0.5 * width_px}) {
    // Points p with n . (p - c) = r on the borders x = const and y = const.
    for (const double x : {-0.5, x1}) {
      if (std::abs(n.y()) < 1e-12) continue;
      const double y = c.y() + (r - n.x() * (x - c.x())) / n.y();
      if (y >= -0.5 && y <= y1) add({x, y});
    }
    for (const double y : {-0.5, y1}) {
      if (std::abs(n.x()) < 1e-12) continue;
      const double x = c.x() + (r - n.y() * (y - c.y())) / n.x();
      if (x >= -0.5 && x <= x1) add({x, y});
    }
  }
  if (lo_x > hi_x) return {};
  const int x0 = std::max(0, static_cast<int>(std::floor(lo_x + 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo_y + 0.5)));
  const int xe = std::min(image_width, static_cast<int>(std::ceil(hi_x + 0.5)));
  const int ye = std::min(image_height, static_cast<int>(std::ceil(hi_y + 0.5)));
  if (xe <= x0 || ye <= y0) return {};
  return {x0, y0, xe - x0, ye - y0};
}

void WindowStrip::extract(const cv::Mat& image, const FlareWindow& win) {
  CV_Assert(image.type() == CV_8UC1 && image.cols == win.image_width &&
            image.rows == win.image_height);
  const double s = std::sin(win.alpha_rad);
  const double co = std::cos(win.alpha_rad);
  steep_ = std::abs(s) >= std::abs(co);
  // Strip columns walk the image axis closest to the line; the window's extent across one such
  // image line is w / |sin| (steep) or w / |cos| (flat), at most w * sqrt(2).
  const int n_lines = steep_ ? image.rows : image.cols;
  const int line_len = steep_ ? image.cols : image.rows;
  const double across = steep_ ? s : co;  // component of n along the across image axis
  const double other = steep_ ? co : s;   // component of n along the walked image axis
  const double span = win.width_px / std::abs(across);
  const int nrows = static_cast<int>(std::ceil(span)) + 1;
  const double ca = steep_ ? win.c.x() : win.c.y();  // centre on the across axis
  const double cl = steep_ ? win.c.y() : win.c.x();  // centre on the walked axis

  // Image line t: the window centre is at a(t) = ca - other (t - cl) / across.
  offset_.assign(static_cast<std::size_t>(n_lines), 0);
  lo_.assign(static_cast<std::size_t>(n_lines), 0);
  hi_.assign(static_cast<std::size_t>(n_lines), 0);
  int first = -1;
  int last = -1;
  for (int t = 0; t < n_lines; ++t) {
    const double centre = ca - other * (t - cl) / across;
    const int off = static_cast<int>(std::lround(centre - 0.5 * (nrows - 1)));
    const auto k = static_cast<std::size_t>(t);
    offset_[k] = off;
    lo_[k] = std::max(0, -off);
    hi_[k] = std::min(nrows, line_len - off);
    if (hi_[k] > lo_[k]) {
      if (first < 0) first = t;
      last = t;
    }
  }
  if (first < 0) {
    pixels_.view(nrows, 0, CV_8UC1);
    valid_.view(nrows, 0, CV_8UC1);
    first_ = 0;
    offset_.clear();
    lo_.clear();
    hi_.clear();
    return;
  }
  // Keep the image lines that meet the window (contiguous: the clipped window is convex).
  for (auto* v : {&offset_, &lo_, &hi_}) {
    v->erase(v->begin() + last + 1, v->end());
    v->erase(v->begin(), v->begin() + first);
  }
  first_ = first;
  const int ncols = last - first + 1;
  // Gather into a tall buffer, one row per image line t = first + i (then one transpose into
  // the wide strip). Steep lines: each tall row is a contiguous piece of an image row. Flat
  // lines: each tall row is a piece of an image column; a column walk would touch a new cache
  // line per pixel, so blocks of kFlatBlock columns are transposed whole (the image rows their
  // pieces span: at most nrows + kFlatBlock, the offsets change by at most 1 per column) and
  // each piece is copied out of its transposed row.
  cv::Mat& tall = tall_.view(ncols, nrows, CV_8UC1);
  if (steep_) {
    for (int i = 0; i < ncols; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const int off = offset_[k];
      std::memcpy(tall.ptr<std::uint8_t>(i) + lo_[k],
                  image.ptr<std::uint8_t>(first + i) + off + lo_[k],
                  static_cast<std::size_t>(hi_[k] - lo_[k]));
    }
  } else {
    constexpr int kFlatBlock = 64;
    for (int i0 = 0; i0 < ncols; i0 += kFlatBlock) {
      const int i1 = std::min(ncols, i0 + kFlatBlock);
      int r0 = image.rows;
      int r1 = 0;
      for (int i = i0; i < i1; ++i) {
        const auto k = static_cast<std::size_t>(i);
        r0 = std::min(r0, offset_[k] + lo_[k]);
        r1 = std::max(r1, offset_[k] + hi_[k]);
      }
      cv::Mat& block = flat_block_.view(i1 - i0, r1 - r0, CV_8UC1);
      cv::transpose(image(cv::Rect(first + i0, r0, i1 - i0, r1 - r0)), block);
      for (int i = i0; i < i1; ++i) {
        const auto k = static_cast<std::size_t>(i);
        std::memcpy(tall.ptr<std::uint8_t>(i) + lo_[k],
                    block.ptr<std::uint8_t>(i - i0) + (offset_[k] + lo_[k] - r0),
                    static_cast<std::size_t>(hi_[k] - lo_[k]));
      }
    }
  }
  for (int i = 0; i < ncols; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int lo = lo_[k];
    const int hi = hi_[k];
    std::uint8_t* dst = tall.ptr<std::uint8_t>(i);
    if (lo > 0) std::memset(dst, dst[lo], static_cast<std::size_t>(lo));
    if (hi < nrows) std::memset(dst + hi, dst[hi - 1], static_cast<std::size_t>(nrows - hi));
  }
  cv::transpose(tall, pixels_.view(nrows, ncols, CV_8UC1));
  // valid (row j, column i) = j in [lo_i, hi_i): all set, then the few clipped pixels cleared.
  cv::Mat& valid = valid_.view(nrows, ncols, CV_8UC1);
  valid.setTo(255);
  for (int i = 0; i < ncols; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < lo_[k]; ++j) valid.at<std::uint8_t>(j, i) = 0;
    for (int j = hi_[k]; j < nrows; ++j) valid.at<std::uint8_t>(j, i) = 0;
  }
}

long WindowStrip::valid_count() const {
  long n = 0;
  for (std::size_t i = 0; i < lo_.size(); ++i) n += hi_[i] - lo_[i];
  return n;
}

RegionMap WindowStrip::region_map() const {
  RegionMap m;
  m.col_shift = offset_.data();
  m.swap = steep_;
  m.offset = steep_ ? Eigen::Vector2d(0, first_) : Eigen::Vector2d(first_, 0);
  return m;
}

}  // namespace aotrack::flare
