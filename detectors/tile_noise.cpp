#include "detectors/tile_noise.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace aotrack::detectors {
namespace {

// How many of n positions the sampling start step / 2, step / 2 + step, ... visits.
int sampled(int n, int step) { return n > step / 2 ? (n - step / 2 + step - 1) / step : 0; }

}  // namespace

double histogram_quantile(const std::array<std::uint32_t, 256>& hist, std::uint64_t total,
                          double q) {
  const double target = q * static_cast<double>(total);
  double cum = 0.0;
  for (int v = 0; v < 256; ++v) {
    const double c = hist[static_cast<std::size_t>(v)];
    if (c > 0 && cum + c >= target) {
      return std::max(0.0, v - 0.5 + (target - cum) / c);
    }
    cum += c;
  }
  return 255.0;
}

cv::Rect TileNoiseMap::tile_rect(int index) const {
  const int tx = index % tiles_x_;
  const int ty = index / tiles_x_;
  const cv::Rect r(region_.x + tx * tile_, region_.y + ty * tile_, tile_, tile_);
  return r & region_;
}

float TileNoiseMap::min_threshold(int index) const {
  return std::min(stats(index, 0).threshold, stats(index, 1).threshold);
}

int TileNoiseMap::raise_thresholds(const TileNoiseMap& other) {
  int raised = 0;
  if (other.region_ != region_ || other.tile_ != tile_) return 0;
  for (std::size_t i = 0; i < stats_.size(); ++i) {
    if (other.stats_[i].threshold > stats_[i].threshold) {
      stats_[i].threshold = other.stats_[i].threshold;
      ++raised;
    }
  }
  return raised;
}

void TileNoiseMap::estimate(const cv::Mat& stat, const cv::Mat& valid, const cv::Mat& class_mask,
                            const cv::Rect& region, const TileNoiseParams& p, NoiseModel model,
                            std::array<double, 2> class_factor) {
  region_ = region & cv::Rect(0, 0, stat.cols, stat.rows);
  tile_ = p.tile_px;
  tiles_x_ = region_.empty() ? 0 : (region_.width + tile_ - 1) / tile_;
  tiles_y_ = region_.empty() ? 0 : (region_.height + tile_ - 1) / tile_;
  const int n_tiles = tiles_x_ * tiles_y_;
  hist_.resize(static_cast<std::size_t>(2 * n_tiles));
  stats_.assign(static_cast<std::size_t>(2 * n_tiles), TileStats{});
  if (n_tiles == 0) return;
  // Histograms and per-tile statistics, then what the tiles without enough samples borrow.
  oneapi::tbb::parallel_for(0, n_tiles, [&](int t) {
    estimate_tile(t, stat, valid, class_mask, p, model, class_factor);
  });
  borrow_thresholds(p, class_factor);
}

void TileNoiseMap::estimate_tile(int t, const cv::Mat& stat, const cv::Mat& valid,
                                 const cv::Mat& class_mask, const TileNoiseParams& p,
                                 NoiseModel model, std::array<double, 2> class_factor) {
  const int step = p.subsample;
  const bool has_valid = !valid.empty();
  const bool has_class = !class_mask.empty();
  auto& h0 = hist_[static_cast<std::size_t>(2 * t)];
  auto& h1 = hist_[static_cast<std::size_t>(2 * t + 1)];
  h0.fill(0);
  h1.fill(0);
  // Without a class mask: two histograms for alternate samples (a response is mostly a few
  // small values, and one histogram would serialise on the same counters), branch-free.
  std::array<std::uint32_t, 256> h0b{};
  const cv::Rect r = tile_rect(t);
  for (int y = r.y + step / 2; y < r.y + r.height; y += step) {
    const std::uint8_t* s = stat.ptr<std::uint8_t>(y);
    const std::uint8_t* m = has_valid ? valid.ptr<std::uint8_t>(y) : nullptr;
    const std::uint8_t* c = has_class ? class_mask.ptr<std::uint8_t>(y) : nullptr;
    const int x0 = r.x + step / 2;
    const int x1 = r.x + r.width;
    if (c == nullptr) {
      int x = x0;
      if (m == nullptr) {
        for (; x + step < x1; x += 2 * step) {
          ++h0[s[x]];
          ++h0b[s[x + step]];
        }
        if (x < x1) ++h0[s[x]];
      } else {
        for (; x + step < x1; x += 2 * step) {
          h0[s[x]] += static_cast<std::uint32_t>(m[x] != 0);
          h0b[s[x + step]] += static_cast<std::uint32_t>(m[x + step] != 0);
        }
        if (x < x1) h0[s[x]] += static_cast<std::uint32_t>(m[x] != 0);
      }
    } else {
      for (int x = x0; x < x1; x += step) {
        if (m != nullptr && m[x] == 0) continue;
        if (c != nullptr && c[x] != 0) {
          ++h1[s[x]];
        } else {
          ++h0[s[x]];
        }
      }
    }
  }
  for (std::size_t v = 0; v < 256; ++v) h0[v] += h0b[v];
  const int possible = sampled(r.height, step) * sampled(r.width, step);
  for (int cls = 0; cls < 2; ++cls) {
    const auto& h = cls == 0 ? h0 : h1;
    std::uint64_t total = 0;
    for (std::uint32_t v : h) total += v;
    TileStats& st = stats_[static_cast<std::size_t>(2 * t + cls)];
    st.samples = static_cast<int>(total);
    if (total == 0 || static_cast<double>(total) < p.min_valid_fraction * possible) {
      st.borrowed = true;
      continue;
    }
    double median = histogram_quantile(h, total, 0.5);
    double sigma = 0.0;
    double thr = 0.0;
    if (model == NoiseModel::kUpperTail) {
      sigma = std::max(p.min_sigma_dn, histogram_quantile(h, total, 0.8413) - median);
      thr = median + p.k_sigma * sigma;
    } else {
      sigma = std::max(p.min_sigma_dn, median / 0.6745);
      median = 0.0;
      thr = p.k_sigma * sigma;
    }
    thr = std::max(p.min_threshold_dn, thr) * class_factor[static_cast<std::size_t>(cls)];
    st.median = static_cast<float>(median);
    st.sigma = static_cast<float>(sigma);
    st.threshold = static_cast<float>(thr);
  }
}

void TileNoiseMap::borrow_thresholds(const TileNoiseParams& p, std::array<double, 2> class_factor) {
  const int n_tiles = tiles_x_ * tiles_y_;
  // Tile classes without enough samples borrow: neighbours, frame, other class, floor.
  auto median_of = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  auto median_of_n = [](std::array<float, 9>& v, std::size_t n) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(n / 2),
                     v.begin() + static_cast<long>(n));
    return v[n / 2];
  };
  std::array<float, 2> frame_thr{};
  std::array<float, 2> frame_sigma{};
  std::array<float, 2> frame_median{};
  std::array<bool, 2> frame_has{false, false};
  for (int cls = 0; cls < 2; ++cls) {
    std::vector<float>& v = scratch_;
    for (int field = 0; field < 3; ++field) {
      v.clear();
      for (int t = 0; t < n_tiles; ++t) {
        const TileStats& st = stats(t, cls);
        if (st.borrowed) continue;
        v.push_back(field == 0 ? st.threshold : field == 1 ? st.sigma : st.median);
      }
      if (v.empty()) break;
      frame_has[static_cast<std::size_t>(cls)] = true;
      const float m = median_of(v);
      (field == 0   ? frame_thr
       : field == 1 ? frame_sigma
                    : frame_median)[static_cast<std::size_t>(cls)] = m;
    }
  }
  const float floor_sigma = static_cast<float>(p.min_sigma_dn);
  for (int cls = 0; cls < 2; ++cls) {
    const auto c = static_cast<std::size_t>(cls);
    for (int t = 0; t < n_tiles; ++t) {
      TileStats& st = stats_[static_cast<std::size_t>(2 * t + cls)];
      if (!st.borrowed) continue;
      float thr = 0.0f;
      float sig = 0.0f;
      float med = 0.0f;
      std::array<float, 9> thr_n{};
      std::array<float, 9> sig_n{};
      std::array<float, 9> med_n{};
      std::size_t n = 0;
      const int tx = t % tiles_x_;
      const int ty = t / tiles_x_;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = tx + dx;
          const int ny = ty + dy;
          if (nx < 0 || ny < 0 || nx >= tiles_x_ || ny >= tiles_y_) continue;
          const TileStats& ns = stats(ny * tiles_x_ + nx, cls);
          if (ns.borrowed) continue;
          thr_n[n] = ns.threshold;
          sig_n[n] = ns.sigma;
          med_n[n] = ns.median;
          ++n;
        }
      }
      if (n > 0) {
        thr = median_of_n(thr_n, n);
        sig = median_of_n(sig_n, n);
        med = median_of_n(med_n, n);
      } else if (frame_has[c]) {
        thr = frame_thr[c];
        sig = frame_sigma[c];
        med = frame_median[c];
      } else if (frame_has[1 - c]) {
        const double f = class_factor[c] / class_factor[1 - c];
        thr = static_cast<float>(frame_thr[1 - c] * f);
        sig = frame_sigma[1 - c];
        med = frame_median[1 - c];
      } else {
        sig = floor_sigma;
        thr = static_cast<float>(std::max(p.min_threshold_dn, p.k_sigma * p.min_sigma_dn) *
                                 class_factor[c]);
      }
      st.threshold = thr;
      st.sigma = sig;
      st.median = med;
    }
  }
}

}  // namespace aotrack::detectors
