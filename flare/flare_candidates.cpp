#include "flare/flare_candidates.h"

#include <limits>
#include <opencv2/imgproc.hpp>

namespace aotrack::flare {

CandidateParams CandidateParams::from_config(const FlareConfig& cfg, int image_width) {
  CandidateParams p;
  p.block = cfg.scaled_odd(cfg.threshold_block_px, image_width);
  p.offset = cfg.threshold_offset;
  p.opening = cfg.opening_px <= 1 ? 1 : cfg.scaled_odd(cfg.opening_px, image_width);
  p.smooth =
      cfg.threshold_smooth_px <= 1 ? 1 : cfg.scaled_odd(cfg.threshold_smooth_px, image_width);
  p.min_area = std::max(2.0, cfg.scaled_area(cfg.min_area_px, image_width));
  p.max_area = cfg.scaled_area(cfg.max_area_px, image_width);
  p.sun_disk_min_area = cfg.scaled_area(cfg.sun_disk_min_area_px, image_width);
  p.saturation = cfg.saturation_level;
  return p;
}

double component_weight(const FlareCandidate& c, double threshold_offset) {
  const double rel = std::clamp(c.contrast / std::max(threshold_offset, 1.0), 0.5, 5.0);
  return std::sqrt(c.area_px) * rel;
}

void reject_clutter(std::vector<FlareCandidate>& cands, double radius_px, int max_neighbours) {
  // Sorted by u, each candidate scans only the neighbours within radius in u.
  std::vector<std::size_t> order(cands.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&cands](std::size_t a, std::size_t b) {
    return cands[a].centre_px.x() < cands[b].centre_px.x();
  });
  const double r2 = radius_px * radius_px;
  std::vector<int> count(cands.size(), 0);
  for (std::size_t a = 0; a < order.size(); ++a) {
    const Eigen::Vector2d& pa = cands[order[a]].centre_px;
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const Eigen::Vector2d& pb = cands[order[b]].centre_px;
      if (pb.x() - pa.x() > radius_px) break;
      if ((pb - pa).squaredNorm() <= r2) {
        ++count[order[a]];
        ++count[order[b]];
      }
    }
  }
  for (std::size_t i = 0; i < cands.size(); ++i) {
    if (cands[i].reject == RejectReason::kNone && count[i] > max_neighbours) {
      cands[i].reject = RejectReason::kClutter;
    }
  }
}

void CandidateExtractor::threshold(const cv::Mat& grey, const CandidateParams& p,
                                   const WindowStrip* strip) {
  // Bright = above the local mean (a box of `block`, borders replicated, as
  // cv::adaptiveThreshold's MEAN_C) by more than `offset`; saturated pixels are bright whatever
  // their surroundings (inside the sun's disk the local mean is saturated too). The mean is kept
  // for the candidates' contrast. One fused pass also clears the strip's out-of-image pixels.
  cv::Mat& mean = mean_.view(grey.rows, grey.cols, CV_8UC1);
  cv::boxFilter(grey, mean, CV_8U, cv::Size(p.block, p.block), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  // The test is on the image averaged over a small box (a matched filter for a disc): a faint
  // ghost a few grey levels above its surroundings then clears the offset as one blob instead
  // of as noise-riddled pieces the opening removes.
  const cv::Mat* tested = &grey;
  if (p.smooth > 1) {
    cv::Mat& sm = smooth_.view(grey.rows, grey.cols, CV_8UC1);
    cv::boxFilter(grey, sm, CV_8U, cv::Size(p.smooth, p.smooth), cv::Point(-1, -1), true,
                  cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    tested = &sm;
  }
  cv::Mat& bin = bin_.view(grey.rows, grey.cols, CV_8UC1);
  const int off = std::clamp(static_cast<int>(std::floor(p.offset)), 0, 255);
  const auto sat = static_cast<std::uint8_t>(std::clamp(p.saturation, 0, 255));
  const int rows = grey.rows;
  const int cols = grey.cols;
  const auto thr = static_cast<std::uint8_t>(std::min(255, off));
  for (int r = 0; r < rows; ++r) {
    // Locals and restrict so that the loop vectorises (the writes cannot alias the inputs).
    const std::uint8_t* __restrict g = tested->ptr<std::uint8_t>(r);
    const std::uint8_t* __restrict raw = grey.ptr<std::uint8_t>(r);
    const std::uint8_t* __restrict mu = mean.ptr<std::uint8_t>(r);
    const std::uint8_t* __restrict valid =
        strip != nullptr ? strip->valid().ptr<std::uint8_t>(r) : nullptr;
    std::uint8_t* __restrict b = bin.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      // g - mu > off without overflow: g > mu and (g - mu) > off in 8 bits.
      const std::uint8_t diff = g[c] > mu[c] ? static_cast<std::uint8_t>(g[c] - mu[c]) : 0;
      b[c] = (diff > thr || raw[c] >= sat) ? 255 : 0;
    }
    if (valid != nullptr) {
      for (int c = 0; c < cols; ++c) b[c] &= valid[c];
    }
  }
}

void CandidateExtractor::open(int size) {
  if (size <= 1) return;
  if (kernel_size_ != size) {
    kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(size, size));
    kernel_size_ = size;
  }
  const cv::Mat& bin = bin_.view();
  cv::Mat& out = tmp_.view(bin.rows, bin.cols, CV_8UC1);
  cv::morphologyEx(bin, out, cv::MORPH_OPEN, kernel_, cv::Point(-1, -1), 1,
                   cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::morphologyDefaultBorderValue());
  std::swap(bin_, tmp_);
}

void CandidateExtractor::label_and_measure(const cv::Mat& grey, const CandidateParams& p,
                                           const RegionMap& map,
                                           std::vector<FlareCandidate>& candidates,
                                           std::vector<ExclusionDisc>& exclusions,
                                           double max_elongation) {
  // The components as runs (the window is mostly background); one pass over the runs' pixels
  // gathers the moments of every component.
  const cv::Mat& bin = bin_.view();
  const int n = components_.label(bin);
  const cv::Mat& mean = mean_.view();
  moments_.assign(static_cast<std::size_t>(n), Moments{});
  for (auto& m : moments_) {
    m.x0 = m.y0 = std::numeric_limits<int>::max();
    m.x1 = m.y1 = std::numeric_limits<int>::min();
  }
  const auto sat = static_cast<std::uint8_t>(std::clamp(p.saturation, 0, 255));
  for (const PixelRun& run : components_.runs()) {
    const std::uint8_t* g = grey.ptr<std::uint8_t>(run.row);
    const std::uint8_t* mu = mean.ptr<std::uint8_t>(run.row);
    Moments& m = moments_[static_cast<std::size_t>(run.label)];
    for (int c = run.c0; c < run.c1; ++c) {
      const std::int64_t x = c;
      const std::int64_t y = run.row + (map.col_shift != nullptr ? map.col_shift[c] : 0);
      const double d = std::max(0, static_cast<int>(g[c]) - static_cast<int>(mu[c]));
      ++m.n;
      m.nsat += g[c] >= sat ? 1 : 0;
      m.sx += x;
      m.sy += y;
      m.sxx += x * x;
      m.sxy += x * y;
      m.syy += y * y;
      m.sd += d;
      m.sdx += d * static_cast<double>(x);
      m.sdy += d * static_cast<double>(y);
      m.y0 = std::min(m.y0, static_cast<int>(y));
      m.y1 = std::max(m.y1, static_cast<int>(y));
    }
    m.x0 = std::min(m.x0, run.c0);
    m.x1 = std::max(m.x1, run.c1 - 1);
    m.first_row = m.first_row || run.row == 0;
    m.last_row = m.last_row || run.row == bin.rows - 1;
  }
  const double pixel_area = map.scale * map.scale;
  for (int k = 0; k < n; ++k) {
    const Moments& m = moments_[static_cast<std::size_t>(k)];
    const double area = static_cast<double>(m.n) * pixel_area;
    if (area < p.min_area) continue;
    const double nn = static_cast<double>(m.n);
    const double mx = static_cast<double>(m.sx) / nn;
    const double my = static_cast<double>(m.sy) / nn;
    const bool saturated = m.nsat * 2 >= m.n;
    if (area > p.max_area || (saturated && area >= p.sun_disk_min_area)) {
      ExclusionDisc e;
      e.centre_px = map.to_image(mx, my);
      double r2 = 0.0;
      for (const auto& corner : {map.to_image(m.x0, m.y0), map.to_image(m.x1, m.y0),
                                 map.to_image(m.x0, m.y1), map.to_image(m.x1, m.y1)}) {
        r2 = std::max(r2, (corner - e.centre_px).squaredNorm());
      }
      e.radius_px = std::sqrt(r2);
      e.area_px = area;
      e.saturated = saturated;
      exclusions.push_back(e);
      continue;
    }
    FlareCandidate c;
    c.area_px = area;
    c.contrast = m.sd / nn;
    c.centre_px = m.sd > 1e-9 ? map.to_image(m.sdx / m.sd, m.sdy / m.sd) : map.to_image(mx, my);
    // Second moments (region units), plus the spread of one pixel (1/12 per axis) so that a
    // one-pixel-wide line still has a finite ratio. The shear of a strip (<= 1 px per row) is
    // left in: it changes the ratio of a round blob by a few percent.
    const double cxx = static_cast<double>(m.sxx) / nn - mx * mx + 1.0 / 12.0;
    const double cyy = static_cast<double>(m.syy) / nn - my * my + 1.0 / 12.0;
    const double cxy = static_cast<double>(m.sxy) / nn - mx * my;
    const double tr = cxx + cyy;
    const double disc = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double l1 = 0.5 * tr + disc;
    const double l2 = std::max(0.5 * tr - disc, 1e-12);
    c.elongation = std::sqrt(l1 / l2);
    // A uniform disc of radius R has variance R^2 / 4 along every axis.
    c.radius_px = 2.0 * std::sqrt(l1) * map.scale;
    // A disc cut along a chord keeps its width along the chord (the major axis) and loses extent
    // across it, its centroid moving into the kept part: a half disc's by 0.42 R, where the
    // allowance R - 2 sqrt(l2) is 0.47 R. At most R / 2: an elongated blob says little more.
    c.mask_radius_px =
        c.radius_px + std::min(2.0 * (std::sqrt(l1) - std::sqrt(l2)), std::sqrt(l1)) * map.scale;
    if (c.elongation > max_elongation) c.reject = RejectReason::kElongated;
    // On a strip (col_shift set) the first and last rows are the window's two edges.
    if (map.col_shift != nullptr) c.window_edges = (m.first_row ? 1 : 0) + (m.last_row ? 1 : 0);
    c.weight = component_weight(c, p.offset);
    candidates.push_back(c);
  }
}

void CandidateExtractor::extract(const WindowStrip& strip, const CandidateParams& p,
                                 std::vector<FlareCandidate>& candidates,
                                 std::vector<ExclusionDisc>& exclusions, double max_elongation) {
  candidates.clear();
  exclusions.clear();
  if (strip.rows() < 3 || strip.cols() < 3) return;
  threshold(strip.pixels(), p, &strip);
  open(p.opening);
  const RegionMap map = strip.region_map();
  label_and_measure(strip.pixels(), p, map, candidates, exclusions, max_elongation);
}

void CandidateExtractor::extract_image(const cv::Mat& grey, double scale, const CandidateParams& p,
                                       std::vector<FlareCandidate>& candidates,
                                       std::vector<ExclusionDisc>& exclusions,
                                       double max_elongation) {
  candidates.clear();
  exclusions.clear();
  if (grey.rows < 3 || grey.cols < 3) return;
  CandidateParams q = p;
  q.block = std::max(3, static_cast<int>(std::lround(p.block / scale)) | 1);
  q.opening =
      p.opening <= 1 ? 1 : std::max(3, static_cast<int>(std::lround(p.opening / scale)) | 1);
  q.smooth = 1;  // a reduced image is already an average over scale x scale pixels
  threshold(grey, q, nullptr);
  open(q.opening);
  RegionMap map;
  map.scale = scale;
  map.offset = Eigen::Vector2d::Constant(0.5 * (scale - 1.0));
  label_and_measure(grey, q, map, candidates, exclusions, max_elongation);
}

}  // namespace aotrack::flare
