#include "detectors/block_warp.h"

#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "detectors/infinite_homography.h"

namespace aotrack::detectors {
namespace {

// Weights in 1/16 px: both interpolation stages then fit 16-bit lanes (255 * 16 * 16 < 2^16),
// which the compiler vectorises; the position is rounded to 1/32 px at worst, well inside the
// block approximation's own error.
constexpr int kFracBits = 4;
constexpr int kOne = 1 << kFracBits;

// Where the previous frame is sampled for a current pixel, minus the pixel.
Eigen::Vector2d source_offset(const Eigen::Matrix3d& H_inv, double x, double y) {
  return apply_homography(H_inv, {x, y}) - Eigen::Vector2d(x, y);
}

Eigen::Vector2d block_centre(const cv::Rect& r) {
  return {r.x + 0.5 * (r.width - 1), r.y + 0.5 * (r.height - 1)};
}

double block_error(const Eigen::Matrix3d& H_inv, const cv::Rect& r) {
  const Eigen::Vector2d c = block_centre(r);
  const Eigen::Vector2d d0 = source_offset(H_inv, c.x(), c.y());
  double e = 0.0;
  for (int cx : {r.x, r.x + r.width - 1}) {
    for (int cy : {r.y, r.y + r.height - 1}) {
      e = std::max(e, (source_offset(H_inv, cx, cy) - d0).norm());
    }
  }
  return e;
}

constexpr int kRootBlock = 128;
constexpr int kMinBlock = 8;

// Calls fn(rect, error) for every leaf of the quadtree under `r` (clipped to the frame).
template <class Fn>
void for_each_block(const Eigen::Matrix3d& H_inv, const cv::Rect& r, double tolerance,
                    const Fn& fn) {
  const double e = block_error(H_inv, r);
  if (e <= tolerance || (r.width <= kMinBlock && r.height <= kMinBlock)) {
    fn(r, e);
    return;
  }
  // Halve the sides longer than the minimum (edge blocks are not square).
  const int hw = r.width > kMinBlock ? (r.width + 1) / 2 : r.width;
  const int hh = r.height > kMinBlock ? (r.height + 1) / 2 : r.height;
  for (const cv::Rect& q : {cv::Rect(r.x, r.y, hw, hh), cv::Rect(r.x + hw, r.y, r.width - hw, hh),
                            cv::Rect(r.x, r.y + hh, hw, r.height - hh),
                            cv::Rect(r.x + hw, r.y + hh, r.width - hw, r.height - hh)}) {
    if (!q.empty()) for_each_block(H_inv, q, tolerance, fn);
  }
}

// Calls fn(rect, error) for every block of the frame, one TBB task per row of root blocks.
template <class Fn>
void for_each_block_parallel(const Eigen::Matrix3d& H_inv, cv::Size size, double tolerance,
                             const Fn& fn) {
  const int nbx = (size.width + kRootBlock - 1) / kRootBlock;
  const int nby = (size.height + kRootBlock - 1) / kRootBlock;
  const cv::Rect frame(0, 0, size.width, size.height);
  oneapi::tbb::parallel_for(0, nby, [&](int by) {
    for (int bx = 0; bx < nbx; ++bx) {
      const cv::Rect root =
          cv::Rect(bx * kRootBlock, by * kRootBlock, kRootBlock, kRootBlock) & frame;
      for_each_block(H_inv, root, tolerance, fn);
    }
  });
}

struct Shift {
  int ix = 0;
  int iy = 0;
  int wx = 0;  // [1/16 px]
  int wy = 0;
};

Shift block_shift(const Eigen::Matrix3d& H_inv, const cv::Rect& r) {
  const Eigen::Vector2d c = block_centre(r);
  const Eigen::Vector2d d = source_offset(H_inv, c.x(), c.y());
  Shift s;
  const double fx = std::floor(d.x());
  const double fy = std::floor(d.y());
  s.ix = static_cast<int>(fx);
  s.iy = static_cast<int>(fy);
  s.wx = static_cast<int>(std::lround((d.x() - fx) * kOne));
  s.wy = static_cast<int>(std::lround((d.y() - fy) * kOne));
  if (s.wx == kOne) {
    ++s.ix;
    s.wx = 0;
  }
  if (s.wy == kOne) {
    ++s.iy;
    s.wy = 0;
  }
  return s;
}

}  // namespace

BlockWarpPlan plan_block_warp(const Eigen::Matrix3d& H, cv::Size size, double tolerance_px) {
  const Eigen::Matrix3d H_inv = H.inverse();
  BlockWarpPlan plan;
  plan.tolerance_px = tolerance_px;
  const cv::Rect frame(0, 0, size.width, size.height);
  for (int y = 0; y < size.height; y += kRootBlock) {
    for (int x = 0; x < size.width; x += kRootBlock) {
      for_each_block(H_inv, cv::Rect(x, y, kRootBlock, kRootBlock) & frame, tolerance_px,
                     [&plan](const cv::Rect& r, double e) {
                       ++plan.blocks;
                       plan.min_block_px = std::min({plan.min_block_px, r.width, r.height});
                       plan.max_error_px = std::max(plan.max_error_px, e);
                     });
    }
  }
  return plan;
}

void block_warp(const cv::Mat& previous, const cv::Mat& current, const Eigen::Matrix3d& H,
                const BlockWarpPlan& plan, cv::Mat& warped, cv::Mat& valid) {
  const cv::Size size = current.size();
  warped.create(size, CV_8UC1);
  valid.create(size, CV_8UC1);
  const Eigen::Matrix3d H_inv = H.inverse();
  const int w = size.width;
  const int h = size.height;

  for_each_block_parallel(H_inv, size, plan.tolerance_px, [&](const cv::Rect& block, double) {
    {
      // A local copy: stores through uint8_t pointers may alias a referenced rect, which
      // would keep the compiler from vectorising the loops below.
      const cv::Rect r = block;
      const Shift s = block_shift(H_inv, r);
      const auto wx0 = static_cast<std::uint16_t>(kOne - s.wx);
      const auto wx1 = static_cast<std::uint16_t>(s.wx);
      const auto wy0 = static_cast<std::uint16_t>(kOne - s.wy);
      const auto wy1 = static_cast<std::uint16_t>(s.wy);
      const int w00 = (kOne - s.wx) * (kOne - s.wy);
      const int w01 = s.wx * (kOne - s.wy);
      const int w10 = (kOne - s.wx) * s.wy;
      const int w11 = s.wx * s.wy;
      const bool inside = r.x + s.ix >= 0 && r.y + s.iy >= 0 &&
                          r.x + r.width + s.ix <= w - 1 && r.y + r.height + s.iy <= h - 1;
      for (int y = r.y; y < r.y + r.height; ++y) {
        std::uint8_t* out = warped.ptr<std::uint8_t>(y);
        std::uint8_t* ok = valid.ptr<std::uint8_t>(y);
        const int sy = y + s.iy;
        if (inside) {
          const std::uint8_t* s0 = previous.ptr<std::uint8_t>(sy) + s.ix;
          const std::uint8_t* s1 = previous.ptr<std::uint8_t>(sy + 1) + s.ix;
          if (s.wx == 0 && s.wy == 0) {
            std::memcpy(out + r.x, s0 + r.x, static_cast<std::size_t>(r.width));
          } else {
            const int x0 = r.x;
            const int x1 = r.x + r.width;
            for (int x = x0; x < x1; ++x) {
              const auto h0 = static_cast<std::uint16_t>(s0[x] * wx0 + s0[x + 1] * wx1);
              const auto h1 = static_cast<std::uint16_t>(s1[x] * wx0 + s1[x + 1] * wx1);
              const auto v = static_cast<std::uint16_t>(h0 * wy0 + h1 * wy1 + 128);
              out[x] = static_cast<std::uint8_t>(v >> (2 * kFracBits));
            }
          }
          std::memset(ok + r.x, 255, static_cast<std::size_t>(r.width));
          continue;
        }
        // Border block: per pixel, the current frame's value where the source is outside.
        const std::uint8_t* cur = current.ptr<std::uint8_t>(y);
        const bool oky = sy >= 0 && sy + (s.wy > 0 ? 1 : 0) <= h - 1;
        for (int x = r.x; x < r.x + r.width; ++x) {
          const int sx = x + s.ix;
          const bool okx = sx >= 0 && sx + (s.wx > 0 ? 1 : 0) <= w - 1;
          if (!oky || !okx) {
            out[x] = cur[x];
            ok[x] = 0;
            continue;
          }
          const std::uint8_t* s0 = previous.ptr<std::uint8_t>(sy);
          const std::uint8_t* s1 = s.wy > 0 ? previous.ptr<std::uint8_t>(sy + 1) : s0;
          const int x1 = s.wx > 0 ? sx + 1 : sx;
          const int v = s0[sx] * w00 + s0[x1] * w01 + s1[sx] * w10 + s1[x1] * w11;
          out[x] = static_cast<std::uint8_t>((v + (1 << (2 * kFracBits - 1))) >> (2 * kFracBits));
          ok[x] = 255;
        }
      }
    }
  });
}

void block_warp_mask(const cv::Mat& mask, const Eigen::Matrix3d& H, const BlockWarpPlan& plan,
                     cv::Mat& warped) {
  const cv::Size size = mask.size();
  warped.create(size, CV_8UC1);
  const Eigen::Matrix3d H_inv = H.inverse();
  for_each_block_parallel(H_inv, size, plan.tolerance_px, [&](const cv::Rect& block, double) {
    {
      const cv::Rect r = block;
      const Eigen::Vector2d c = block_centre(r);
      const Eigen::Vector2d d = source_offset(H_inv, c.x(), c.y());
      const int ix = static_cast<int>(std::lround(d.x()));
      const int iy = static_cast<int>(std::lround(d.y()));
      for (int y = r.y; y < r.y + r.height; ++y) {
        std::uint8_t* out = warped.ptr<std::uint8_t>(y);
        const int sy = y + iy;
        if (sy < 0 || sy >= size.height) {
          std::memset(out + r.x, 0, static_cast<std::size_t>(r.width));
          continue;
        }
        const std::uint8_t* src = mask.ptr<std::uint8_t>(sy);
        for (int x = r.x; x < r.x + r.width; ++x) {
          const int sx = x + ix;
          out[x] = (sx >= 0 && sx < size.width) ? src[sx] : 0;
        }
      }
    }
  });
}

}  // namespace aotrack::detectors
