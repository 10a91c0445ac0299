#include "detectors/blob_extractor.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aotrack::detectors {
namespace {

core::PixelBox box_union(const core::PixelBox& a, const core::PixelBox& b) {
  const int x0 = std::min(a.x, b.x);
  const int y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width);
  const int y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

// Chebyshev gap between two boxes [px]; <= 0 when they touch or overlap.
int box_gap(const core::PixelBox& a, const core::PixelBox& b) {
  const int gx = std::max(a.x - (b.x + b.width - 1), b.x - (a.x + a.width - 1)) - 1;
  const int gy = std::max(a.y - (b.y + b.height - 1), b.y - (a.y + a.height - 1)) - 1;
  return std::max(gx, gy);
}

}  // namespace

void BlobExtractor::begin(cv::Size frame_size) {
  if (labels_.size() != frame_size || labels_.type() != CV_32S) {
    labels_.create(frame_size, CV_32S);
    labels_.setTo(0);
  }
  blobs_.clear();
  kept_.clear();
  counts_ = BlobCounts{};
}

int BlobExtractor::find(int i) {
  while (parent_[static_cast<std::size_t>(i)] != i) {
    const auto u = static_cast<std::size_t>(i);
    parent_[u] = parent_[static_cast<std::size_t>(parent_[u])];
    i = parent_[u];
  }
  return i;
}

void BlobExtractor::add(const cv::Mat& response, const cv::Mat& class_mask,
                        const TileNoiseMap& noise, const BlobParams& params,
                        core::Polarity polarity) {
  const int n_tiles = noise.tiles_x() * noise.tiles_y();
  if (static_cast<int>(per_tile_.size()) < n_tiles) {
    per_tile_.resize(static_cast<std::size_t>(n_tiles));
  }
  tile_count_.assign(static_cast<std::size_t>(n_tiles), 0);
  const bool has_class = !class_mask.empty();

  oneapi::tbb::parallel_for(0, n_tiles, [&](int t) {
    auto& out = per_tile_[static_cast<std::size_t>(t)];
    out.clear();
    const cv::Rect r = noise.tile_rect(t);
    const float thr_min = noise.min_threshold(t);
    const TileStats& s0 = noise.stats(t, 0);
    const TileStats& s1 = noise.stats(t, 1);
    const float thr[2] = {s0.threshold, s1.threshold};
    const float med[2] = {s0.median, s1.median};
    const auto limit = static_cast<std::size_t>(
        std::floor(params.max_tile_fraction * static_cast<double>(r.area())));
    std::size_t count = 0;
    for (int y = r.y; y < r.y + r.height; ++y) {
      const std::uint8_t* row = response.ptr<std::uint8_t>(y);
      std::uint8_t mx = 0;
      for (int x = r.x; x < r.x + r.width; ++x) mx = std::max(mx, row[x]);
      if (static_cast<float>(mx) <= thr_min) continue;
      const std::uint8_t* c = has_class ? class_mask.ptr<std::uint8_t>(y) : nullptr;
      for (int x = r.x; x < r.x + r.width; ++x) {
        const float v = row[x];
        if (v <= thr_min) continue;
        const int cls = (c != nullptr && c[x] != 0) ? 1 : 0;
        if (v <= thr[cls]) continue;
        ++count;
        if (count <= limit) out.push_back({x, y, v, std::max(v - med[cls], 0.5f), t, cls});
      }
    }
    tile_count_[static_cast<std::size_t>(t)] = static_cast<long>(count);
    if (count > limit) out.clear();  // clutter
  });

  const std::size_t first = cand_.size();
  for (int t = 0; t < n_tiles; ++t) {
    const auto& v = per_tile_[static_cast<std::size_t>(t)];
    const long count = tile_count_[static_cast<std::size_t>(t)];
    if (count > static_cast<long>(v.size())) {
      ++counts_.clutter_tiles;
      counts_.clutter_pixels += count;
      continue;
    }
    if (static_cast<long>(cand_.size() + v.size()) > params.max_candidates) {
      ++counts_.clutter_tiles;
      counts_.clutter_pixels += static_cast<long>(v.size());
      continue;
    }
    cand_.insert(cand_.end(), v.begin(), v.end());
  }
  counts_.candidates += static_cast<long>(cand_.size() - first);
  components(noise, polarity);
}

void BlobExtractor::components(const TileNoiseMap& noise, core::Polarity polarity) {
  const int n = static_cast<int>(cand_.size());
  parent_.resize(static_cast<std::size_t>(n));
  std::iota(parent_.begin(), parent_.end(), 0);
  for (int i = 0; i < n; ++i) {
    const Candidate& c = cand_[static_cast<std::size_t>(i)];
    labels_.at<int>(c.y, c.x) = i + 1;
  }
  const int w = labels_.cols;
  const int h = labels_.rows;
  auto unite = [this](int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) {
      parent_[static_cast<std::size_t>(b)] = a;
    } else {
      parent_[static_cast<std::size_t>(a)] = b;
    }
  };
  for (int i = 0; i < n; ++i) {
    const Candidate& c = cand_[static_cast<std::size_t>(i)];
    if (c.x + 1 < w) {
      const int l = labels_.at<int>(c.y, c.x + 1);
      if (l != 0) unite(i, l - 1);
    }
    if (c.y + 1 < h) {
      const int* below = labels_.ptr<int>(c.y + 1);
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x + dx;
        if (x < 0 || x >= w) continue;
        if (below[x] != 0) unite(i, below[x] - 1);
      }
    }
  }
  root_blob_.assign(static_cast<std::size_t>(n), -1);
  const std::size_t first_blob = blobs_.size();
  for (int i = 0; i < n; ++i) {
    const Candidate& c = cand_[static_cast<std::size_t>(i)];
    const int root = find(i);
    int& bi = root_blob_[static_cast<std::size_t>(root)];
    if (bi < 0) {
      bi = static_cast<int>(blobs_.size());
      Blob b;
      b.box = {c.x, c.y, 1, 1};
      b.polarity = polarity;
      b.peak = -1.0f;
      blobs_.push_back(b);
    }
    Blob& b = blobs_[static_cast<std::size_t>(bi)];
    ++b.area_px;
    b.box = box_union(b.box, {c.x, c.y, 1, 1});
    b.sum_w += c.weight;
    b.sum_wx += static_cast<double>(c.weight) * c.x;
    b.sum_wy += static_cast<double>(c.weight) * c.y;
    if (c.value > b.peak) {
      b.peak = c.value;
      b.peak_x = c.x;
      b.peak_y = c.y;
      const TileStats& st = noise.stats(c.tile, c.cls);
      b.median = st.median;
      b.sigma = std::max(st.sigma, 1e-3f);
    }
  }
  counts_.components += static_cast<int>(blobs_.size() - first_blob);
  for (const Candidate& c : cand_) labels_.at<int>(c.y, c.x) = 0;
  cand_.clear();
}

const std::vector<Blob>& BlobExtractor::finish(const BlobParams& params) {
  const int n = static_cast<int>(blobs_.size());
  order_.resize(static_cast<std::size_t>(n));
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    const Blob& x = blobs_[static_cast<std::size_t>(a)];
    const Blob& y = blobs_[static_cast<std::size_t>(b)];
    if (x.score() != y.score()) return x.score() > y.score();
    if (x.peak_y != y.peak_y) return x.peak_y < y.peak_y;
    return x.peak_x < y.peak_x;
  });

  // Grid of kept groups, each registered in every cell its box grown by the radius touches.
  const int r = static_cast<int>(std::ceil(params.merge_radius_px));
  const int cell = std::max(32, 2 * r);
  const int gw = labels_.cols / cell + 1;
  const int gh = labels_.rows / cell + 1;
  if (static_cast<int>(grid_.size()) < gw * gh) grid_.resize(static_cast<std::size_t>(gw * gh));
  for (auto& g : grid_) g.clear();
  auto cells = [&](const core::PixelBox& b, int grow, auto&& fn) {
    const int cx0 = std::max(0, (b.x - grow) / cell);
    const int cy0 = std::max(0, (b.y - grow) / cell);
    const int cx1 = std::min(gw - 1, std::max(0, b.x + b.width - 1 + grow) / cell);
    const int cy1 = std::min(gh - 1, std::max(0, b.y + b.height - 1 + grow) / cell);
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) fn(grid_[static_cast<std::size_t>(cy * gw + cx)]);
    }
  };
  kept_.clear();
  for (int idx : order_) {
    const Blob& b = blobs_[static_cast<std::size_t>(idx)];
    int into = -1;
    cells(b.box, 0, [&](const std::vector<int>& g) {
      for (int k : g) {
        if ((into < 0 || k < into) && box_gap(kept_[static_cast<std::size_t>(k)].box, b.box) <= r) {
          into = k;
        }
      }
    });
    if (into < 0) {
      kept_.push_back(b);
      const int k = static_cast<int>(kept_.size()) - 1;
      cells(b.box, r, [&](std::vector<int>& g) { g.push_back(k); });
      continue;
    }
    Blob& k = kept_[static_cast<std::size_t>(into)];
    k.area_px += b.area_px;
    k.box = box_union(k.box, b.box);
    k.sum_w += b.sum_w;
    k.sum_wx += b.sum_wx;
    k.sum_wy += b.sum_wy;
    cells(k.box, r, [&](std::vector<int>& g) {
      if (g.empty() || g.back() != into) g.push_back(into);
    });
  }

  // Limits, then the strongest max_detections (kept_ is in order of decreasing score).
  blobs_.clear();
  for (const Blob& b : kept_) {
    const double lo = std::min(b.box.width, b.box.height);
    const double hi = std::max(b.box.width, b.box.height);
    if (b.area_px < params.min_area_px || b.area_px > params.max_area_px ||
        hi / lo > params.max_elongation) {
      ++counts_.rejected_shape;
      continue;
    }
    if (static_cast<int>(blobs_.size()) >= params.max_detections) {
      ++counts_.dropped_over_max;
      continue;
    }
    blobs_.push_back(b);
  }
  return blobs_;
}

}  // namespace aotrack::detectors
