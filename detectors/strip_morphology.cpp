#include "detectors/strip_morphology.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace aotrack::detectors {
namespace {

bool is_compound(int op) {
  return op == cv::MORPH_OPEN || op == cv::MORPH_CLOSE || op == cv::MORPH_TOPHAT ||
         op == cv::MORPH_BLACKHAT;
}
// Opening (and the white top-hat) erodes first; closing (and the black top-hat) dilates first.
int inner_op(int op) {
  return (op == cv::MORPH_OPEN || op == cv::MORPH_TOPHAT) ? cv::MORPH_ERODE : cv::MORPH_DILATE;
}
int outer_op(int op) {
  return inner_op(op) == cv::MORPH_ERODE ? cv::MORPH_DILATE : cv::MORPH_ERODE;
}
// Default border of cv::morphologyEx (values outside the image never win). A source that is a
// ROI is read around it from its parent, as in OpenCV.
void basic(int op, const cv::Mat& src, cv::Mat& dst, const cv::Mat& kernel) {
  if (op == cv::MORPH_ERODE) {
    cv::erode(src, dst, kernel);
  } else {
    cv::dilate(src, dst, kernel);
  }
}

}  // namespace

cv::Mat make_structuring_element(const StructuringElement& e) {
  int shape = cv::MORPH_RECT;
  if (e.shape == ElementShape::kEllipse) shape = cv::MORPH_ELLIPSE;
  if (e.shape == ElementShape::kCross) shape = cv::MORPH_CROSS;
  // A line pair's extent is that of the rectangle (MorphologicalDetector builds its two lines).
  return cv::getStructuringElement(shape, cv::Size(e.width_px, e.height_px));
}

namespace {

// The closing or opening (inner then outer operation) of strip `out` of `src`, computed on the
// strip grown by the kernel's half-size: the grown ROI is read with its surroundings, so its
// inner result next to the strip is exactly the whole image's; only the halo pixels of the
// outer result see the buffer's edge, and they are dropped. Returns the strip's rows of it.
cv::Mat compound_strip(int op, const cv::Mat& src, const cv::Rect& out, const cv::Mat& kernel,
                       cv::Mat& inner, cv::Mat& outer) {
  const cv::Rect image(0, 0, src.cols, src.rows);
  const int hx = kernel.cols / 2;
  const int hy = kernel.rows / 2;
  const cv::Rect grown =
      cv::Rect(out.x - hx, out.y - hy, out.width + 2 * hx, out.height + 2 * hy) & image;
  basic(inner_op(op), src(grown), inner, kernel);
  basic(outer_op(op), inner, outer, kernel);
  return outer(cv::Rect(out.x - grown.x, out.y - grown.y, out.width, out.height));
}

// Grey-level dilation (max) or erosion (min) along the columns over rows [y - r, y + r], clipped
// to the matrix's rows: cv::dilate / cv::erode with a 1 x (2r + 1) rectangle on `src` taken
// alone (OpenCV's default border, which never wins). OpenCV runs that element ~3.5x slower
// than a 15 x 1 one; here it is a sparse table of log2(P) whole-row max/min passes (P the
// largest power of two <= 2r + 1, so that two windows of P rows cover 2r + 1), one pass joining
// two of its rows for each inner row, and the r edge rows at each end row by row; the edge rows
// are left unset at an end where `edge` is false (a strip's halo, where they are not used).
void column_extremum(bool dilate, const cv::Mat& src, cv::Mat& dst, int r, cv::Mat& table,
                     cv::Mat& spare, bool top_edge, bool bottom_edge) {
  auto join = [dilate](const cv::Mat& a, const cv::Mat& b, cv::Mat out) {
    if (dilate) {
      cv::max(a, b, out);
    } else {
      cv::min(a, b, out);
    }
  };
  const int h = src.rows;
  dst.create(src.size(), src.type());
  const int n = h - 2 * r;  // rows whose whole window lies inside
  if (n > 0) {
    int p = 1;
    while (2 * p <= 2 * r + 1) p *= 2;
    // table(y) = extremum over rows [y, y + q - 1], valid for y <= h - q.
    cv::Mat level = src;
    for (int q = 1; q < p; q *= 2) {
      spare.create(src.size(), src.type());
      join(level.rowRange(0, h - 2 * q + 1), level.rowRange(q, h - q + 1),
           spare.rowRange(0, h - 2 * q + 1));
      level = spare;
      std::swap(table, spare);
    }
    join(level.rowRange(0, n), level.rowRange(2 * r - p + 1, 2 * r - p + 1 + n),
         dst.rowRange(r, r + n));
  }
  for (int y = 0; y < h; ++y) {
    if (n > 0 && y == 0 && !top_edge) y = r;
    if (n > 0 && y == r) y = bottom_edge ? r + n : h;
    if (y >= h) break;
    const int a = std::max(0, y - r);
    const int b = std::min(h - 1, y + r);
    cv::Mat row = dst.row(y);
    src.row(a).copyTo(row);
    for (int k = a + 1; k <= b; ++k) join(row, src.row(k), row);
  }
}

// The same along the rows over columns [x - r, x + r] (cv::dilate / cv::erode with a
// (2r + 1) x 1 rectangle on `src` taken alone), row by row in two row buffers that stay in the
// L1 cache: OpenCV's row filter copies each row into a bordered buffer first and is ~3x slower.
template <bool kDilate>
void row_extremum_t(const cv::Mat& src, cv::Mat& dst, int r, std::vector<std::uint8_t>& buf_a,
                    std::vector<std::uint8_t>& buf_b, bool left_edge, bool right_edge) {
  const auto join = [](std::uint8_t a, std::uint8_t b) {
    return kDilate ? std::max(a, b) : std::min(a, b);
  };
  const int w = src.cols;
  dst.create(src.size(), src.type());
  buf_a.resize(static_cast<std::size_t>(w));
  buf_b.resize(static_cast<std::size_t>(w));
  const int n = w - 2 * r;  // columns whose whole window lies inside
  int p = 1;
  while (2 * p <= 2 * r + 1) p *= 2;
  const int shift = 2 * r - p + 1;
  for (int y = 0; y < src.rows; ++y) {
    const std::uint8_t* __restrict s = src.ptr<std::uint8_t>(y);
    std::uint8_t* __restrict d = dst.ptr<std::uint8_t>(y);
    if (n > 0) {
      const std::uint8_t* level = s;
      for (int q = 1; q < p; q *= 2) {
        std::uint8_t* __restrict next = level == buf_a.data() ? buf_b.data() : buf_a.data();
        const std::uint8_t* __restrict cur = level;
        for (int x = 0; x <= w - 2 * q; ++x) next[x] = join(cur[x], cur[x + q]);
        level = next;
      }
      const std::uint8_t* __restrict t = level;
      for (int x = 0; x < n; ++x) d[r + x] = join(t[x], t[x + shift]);
    }
    for (int x = 0; x < w; ++x) {
      if (n > 0 && x == 0 && !left_edge) x = r;
      if (n > 0 && x == r) x = right_edge ? r + n : w;
      if (x >= w) break;
      std::uint8_t v = s[std::max(0, x - r)];
      for (int k = std::max(0, x - r) + 1; k <= std::min(w - 1, x + r); ++k) v = join(v, s[k]);
      d[x] = v;
    }
  }
}

void row_extremum(bool dilate, const cv::Mat& src, cv::Mat& dst, int r,
                  std::vector<std::uint8_t>& buf_a, std::vector<std::uint8_t>& buf_b,
                  bool left_edge, bool right_edge) {
  if (dilate) {
    row_extremum_t<true>(src, dst, r, buf_a, buf_b, left_edge, right_edge);
  } else {
    row_extremum_t<false>(src, dst, r, buf_a, buf_b, left_edge, right_edge);
  }
}

// The row strip i of n of a region.
cv::Rect strip_of(const cv::Rect& region, int i, int n) {
  const int a = region.y + static_cast<int>(static_cast<long long>(region.height) * i / n);
  const int b = region.y + static_cast<int>(static_cast<long long>(region.height) * (i + 1) / n);
  return {region.x, a, region.width, b - a};
}

}  // namespace

int StripMorphology::prepare(const cv::Mat& src, cv::Mat& dst, const cv::Rect& region,
                             int strips) {
  if (dst.size() != src.size() || dst.type() != src.type()) {
    dst.create(src.size(), src.type());
    dst.setTo(0);
  }
  if (region.empty()) return 0;
  const int n = std::clamp(strips, 1, region.height);
  if (static_cast<int>(buffers_.size()) < n) buffers_.resize(static_cast<std::size_t>(n));
  return n;
}

void StripMorphology::apply(const cv::Mat& src, cv::Mat& dst, int op, const cv::Mat& kernel,
                            int strips, const cv::Rect& region_in) {
  const cv::Rect region = region_in & cv::Rect(0, 0, src.cols, src.rows);
  const int n = prepare(src, dst, region, strips);
  oneapi::tbb::parallel_for(0, n, [&](int i) {
    const cv::Rect out = strip_of(region, i, n);
    cv::Mat d = dst(out);
    if (!is_compound(op)) {
      basic(op, src(out), d, kernel);
      return;
    }
    StripBuffers& buf = buffers_[static_cast<std::size_t>(i)];
    const cv::Mat kept = compound_strip(op, src, out, kernel, buf.inner, buf.outer);
    if (op == cv::MORPH_TOPHAT) {
      cv::subtract(src(out), kept, d);
    } else if (op == cv::MORPH_BLACKHAT) {
      cv::subtract(kept, src(out), d);
    } else {
      kept.copyTo(d);
    }
  });
}

void StripMorphology::apply_line_pair(const cv::Mat& src, cv::Mat& dst, int op,
                                      const cv::Mat& horizontal, const cv::Mat& vertical,
                                      int strips, const cv::Rect& region_in) {
  CV_Assert(op == cv::MORPH_TOPHAT || op == cv::MORPH_BLACKHAT);
  CV_Assert(vertical.cols == 1 && cv::countNonZero(vertical) == vertical.rows);
  CV_Assert(horizontal.rows == 1 && cv::countNonZero(horizontal) == horizontal.cols);
  const cv::Rect image(0, 0, src.cols, src.rows);
  const cv::Rect region = region_in & image;
  const int n = prepare(src, dst, region, strips);
  oneapi::tbb::parallel_for(0, n, [&](int i) {
    const cv::Rect out = strip_of(region, i, n);
    cv::Mat d = dst(out);
    StripBuffers& buf = buffers_[static_cast<std::size_t>(i)];
    const bool dilate_first = inner_op(op) == cv::MORPH_DILATE;
    // The horizontal line on the strip's rows grown by twice its half-width, taken alone (as
    // the vertical line below): no halo rows.
    const int hx = horizontal.cols / 2;
    const cv::Rect wide = cv::Rect(out.x - 2 * hx, out.y, out.width + 4 * hx, out.height) & image;
    const bool left = wide.x == 0;
    const bool right = wide.x + wide.width == image.width;
    row_extremum(dilate_first, src(wide), buf.inner, hx, buf.row_a, buf.row_b, left, right);
    row_extremum(!dilate_first, buf.inner, buf.outer, hx, buf.row_a, buf.row_b, left, right);
    const cv::Mat h = buf.outer(cv::Rect(out.x - wide.x, 0, out.width, out.height));
    // The vertical line on the strip grown by twice its half-height, taken alone: its inner
    // result is exact but for the outer half-height rows, which the outer operation of the
    // strip's rows does not reach.
    const int hy = vertical.rows / 2;
    const cv::Rect grown =
        cv::Rect(out.x, out.y - 2 * hy, out.width, out.height + 4 * hy) & image;
    const bool top = grown.y == 0;
    const bool bottom = grown.y + grown.height == image.height;
    column_extremum(dilate_first, src(grown), buf.inner_v, hy, buf.table, buf.spare, top,
                    bottom);
    column_extremum(!dilate_first, buf.inner_v, buf.second, hy, buf.table, buf.spare, top,
                    bottom);
    const cv::Mat v =
        buf.second(cv::Rect(0, out.y - grown.y, out.width, out.height));
    if (op == cv::MORPH_TOPHAT) {
      cv::max(h, v, buf.combined);
      cv::subtract(src(out), buf.combined, d);
    } else {
      cv::min(h, v, buf.combined);
      cv::subtract(buf.combined, src(out), d);
    }
  });
}

}  // namespace aotrack::detectors
