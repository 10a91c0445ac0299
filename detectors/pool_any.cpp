#include "detectors/pool_any.h"

#include <algorithm>

namespace aotrack::detectors {

namespace {

// dst[x] = 255 when any of acc[x f .. x f + f - 1] (clipped to n) is non-zero, else 0, for x in
// [from, width).
void pool_span(const std::uint8_t* acc, int n, int f, std::uint8_t* dst, int from, int width) {
  for (int x = from; x < width; ++x) {
    std::uint8_t any = 0;
    for (int sx = x * f; sx < std::min(n, x * f + f); ++sx) any |= acc[sx];
    dst[x] = any != 0 ? 255 : 0;
  }
}

// The same with F a compile-time constant for the blocks that lie wholly inside the row: the
// inner loop unrolls and vectorises.
template <int F>
void pool_row(const std::uint8_t* acc, int n, std::uint8_t* dst, int width) {
  const int full = std::min(width, n / F);
  for (int x = 0; x < full; ++x) {
    std::uint8_t any = 0;
    for (int k = 0; k < F; ++k) any |= acc[x * F + k];
    dst[x] = any != 0 ? 255 : 0;
  }
  pool_span(acc, n, F, dst, full, width);
}

void pool_row_any(const std::uint8_t* acc, int n, int f, std::uint8_t* dst, int width) {
  switch (f) {
    case 1:
      return pool_row<1>(acc, n, dst, width);
    case 2:
      return pool_row<2>(acc, n, dst, width);
    case 4:
      return pool_row<4>(acc, n, dst, width);
    case 8:
      return pool_row<8>(acc, n, dst, width);
    case 16:
      return pool_row<16>(acc, n, dst, width);
    default:
      return pool_span(acc, n, f, dst, 0, width);
  }
}

}  // namespace

void pool_any(const cv::Mat& mask, int level, cv::Size size, cv::Mat& out,
              std::vector<std::uint8_t>& row) {
  out.create(size, CV_8UC1);
  const int f = 1 << level;
  row.resize(static_cast<std::size_t>(mask.cols));
  const int cols = mask.cols;
  for (int y = 0; y < size.height; ++y) {
    std::fill(row.begin(), row.end(), std::uint8_t{0});
    std::uint8_t* __restrict acc = row.data();
    for (int k = 0; k < f; ++k) {
      const int sy = y * f + k;
      if (sy >= mask.rows) break;
      const std::uint8_t* __restrict src = mask.ptr<std::uint8_t>(sy);
      for (int x = 0; x < cols; ++x) acc[x] |= src[x];  // vectorised (no aliasing)
    }
    pool_row_any(acc, cols, f, out.ptr<std::uint8_t>(y), size.width);
  }
}

}  // namespace aotrack::detectors
