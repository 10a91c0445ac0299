#include "flare/image_direction.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/angles.h"
#include "core/camera.h"

namespace aotrack::flare {
namespace {

// src at 1/2, 1/4, 1/8 into halves[0..2] (area averaging).
void halve(const cv::Mat& src, std::array<cv::Mat, 3>& halves) {
  const cv::Mat* from = &src;
  for (cv::Mat& h : halves) {
    cv::resize(*from, h, cv::Size(from->cols / 2, from->rows / 2), 0, 0, cv::INTER_AREA);
    from = &h;
  }
}

}  // namespace

double window_score(const std::vector<FlareCandidate>& cands, const Eigen::Vector2d& c,
                    double alpha_rad, double half_width_px) {
  const double s = std::sin(alpha_rad);
  const double co = std::cos(alpha_rad);
  double score = 0.0;
  for (const auto& k : cands) {
    if (k.reject != RejectReason::kNone) continue;
    const double r =
        (s * (k.centre_px.x() - c.x()) + co * (k.centre_px.y() - c.y())) / half_width_px;
    if (std::abs(r) <= 1.0) score += k.weight * (1.0 - r * r);
  }
  return score;
}

double sweep_best(const std::vector<FlareCandidate>& cands, const Eigen::Vector2d& c,
                  double from_rad, double to_rad, double step_rad, double half_width_px,
                  double* best_score) {
  double best = core::wrap_line_angle(from_rad);
  double best_s = -1.0;
  const int n = std::max(1, static_cast<int>(std::floor((to_rad - from_rad) / step_rad)) + 1);
  for (int i = 0; i < n; ++i) {
    const double a = from_rad + i * step_rad;
    const double sc = window_score(cands, c, a, half_width_px);
    if (sc > best_s) {
      best_s = sc;
      best = core::wrap_line_angle(a);
    }
  }
  if (best_score != nullptr) *best_score = std::max(0.0, best_s);
  return best;
}

std::optional<SunBlob> find_sun_blob(const cv::Mat& small, double scale, int saturation,
                                     double min_area_px, SunBlobBuffers& buf) {
  // Saturated pixels, padded by one unsaturated pixel so that the image border counts as an
  // edge for the distance transform.
  cv::compare(small, saturation, buf.sat, cv::CMP_GE);
  cv::copyMakeBorder(buf.sat, buf.mask, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const cv::Mat& mask_buf = buf.mask;
  const cv::Mat& labels_buf = buf.labels;
  const cv::Mat& stats_buf = buf.stats;
  const cv::Mat& centroids_buf = buf.centroids;
  const int n =
      cv::connectedComponentsWithStats(buf.mask, buf.labels, buf.stats, buf.centroids, 8, CV_32S);
  if (n <= 1) return std::nullopt;
  cv::distanceTransform(buf.mask, buf.dist, cv::DIST_L2, cv::DIST_MASK_3);
  const cv::Mat& dist = buf.dist;
  std::vector<float> inscribed(static_cast<std::size_t>(n), 0.0f);
  for (int r = 0; r < mask_buf.rows; ++r) {
    const int* l = labels_buf.ptr<int>(r);
    const float* d = dist.ptr<float>(r);
    for (int c = 0; c < mask_buf.cols; ++c) {
      auto& v = inscribed[static_cast<std::size_t>(l[c])];
      v = std::max(v, d[c]);
    }
  }
  std::optional<SunBlob> best;
  double best_inscribed = 0.0;
  for (int k = 1; k < n; ++k) {
    const int* st = stats_buf.ptr<int>(k);
    const double area = st[cv::CC_STAT_AREA] * scale * scale;
    if (area < min_area_px) continue;
    // A solid disc: its inscribed radius is close to the radius of a disc of its area (sun
    // spikes and a cut at the image edge lower it to ~0.75). Sun glint on water and bright
    // cloud are ragged: 0.3-0.55 on the AOT frames.
    const double equiv = std::sqrt(st[cv::CC_STAT_AREA] / core::kPi);
    const double ins = inscribed[static_cast<std::size_t>(k)];
    if (ins < 0.65 * equiv || ins <= best_inscribed) continue;
    best_inscribed = ins;
    const double* cen = centroids_buf.ptr<double>(k);
    SunBlob b;
    b.centre_px = {(cen[0] - 1.0) * scale + 0.5 * (scale - 1.0),
                   (cen[1] - 1.0) * scale + 0.5 * (scale - 1.0)};
    b.area_px = area;
    b.radius_px = std::sqrt(area / core::kPi);
    best = b;
  }
  return best;
}

void ImageDirectionSearch::extract_global(const cv::Mat& image, const FlareConfig& cfg,
                                          DirectionEstimate& est) {
  // Halvings of the image to 1/kSunFactor (OpenCV's area resize is much faster for a factor of 2
  // than for larger ones); the global candidates at 1/k come from the same chain when k is a
  // power of two.
  halve(image, halves_);
  const int k = cfg.fallback_factor(image.cols);
  small_ = k == 1 ? image : halves_[k == 2 ? 0 : k == 4 ? 1 : 2];
  const CandidateParams p = CandidateParams::from_config(cfg, image.cols);
  const cv::Mat& tiny = halves_.back();
  est.sun = find_sun_blob(tiny, kSunFactor, p.saturation, p.sun_disk_min_area, sun_buf_);
  extractor_.extract_image(small_, k, p, cands_, exclusions_, cfg.max_elongation);
  const double margin = cfg.scaled(cfg.blooming_margin_px, image.cols);
  for (auto& cand : cands_) {
    if (cand.reject != RejectReason::kNone) continue;
    if (est.sun && (cand.centre_px - est.sun->centre_px).norm() <=
                       cfg.sun_exclusion_factor * est.sun->radius_px + margin) {
      cand.reject = RejectReason::kSunDisk;
      continue;
    }
    for (const auto& d : exclusions_) {
      if ((cand.centre_px - d.centre_px).norm() <= d.radius_px + margin) {
        cand.reject = RejectReason::kBlooming;
        break;
      }
    }
  }
  reject_clutter(cands_, cfg.scaled(cfg.clutter_radius_px, image.cols), cfg.clutter_max_neighbours);
  for (const auto& cand : cands_) est.candidates += cand.reject == RejectReason::kNone ? 1 : 0;
}

std::optional<SunBlob> ImageDirectionSearch::find_sun_near(const cv::Mat& image,
                                                           const Eigen::Vector2d& near_px,
                                                           double radius_px,
                                                           const FlareConfig& cfg) {
  // The region, its origin and size multiples of the downsampling factor so that each tiny pixel
  // averages whole image pixels as in the global path.
  constexpr int f = kSunFactor;
  const auto down = [](double v) { return static_cast<int>(std::floor(v / f)) * f; };
  const int x0 = std::max(0, down(near_px.x() - radius_px));
  const int y0 = std::max(0, down(near_px.y() - radius_px));
  const int x1 = std::min(down(image.cols), down(near_px.x() + radius_px) + f);
  const int y1 = std::min(down(image.rows), down(near_px.y() + radius_px) + f);
  if (x1 - x0 < 2 * f || y1 - y0 < 2 * f) return std::nullopt;
  halve(image(cv::Rect(x0, y0, x1 - x0, y1 - y0)), near_halves_);
  const cv::Mat& tiny = near_halves_.back();
  const CandidateParams p = CandidateParams::from_config(cfg, image.cols);
  std::optional<SunBlob> b =
      find_sun_blob(tiny, static_cast<double>(f), p.saturation, p.sun_disk_min_area, near_buf_);
  if (!b) return std::nullopt;
  b->centre_px += Eigen::Vector2d(x0, y0);
  if ((b->centre_px - near_px).norm() > radius_px) return std::nullopt;
  return b;
}

DirectionEstimate ImageDirectionSearch::search(const cv::Mat& image, const Eigen::Vector2d& c,
                                               const FlareConfig& cfg, double window_width_px) {
  DirectionEstimate est;
  extract_global(image, cfg, est);

  const double half = 0.5 * window_width_px;
  const double coarse = core::deg2rad(cfg.coarse_step_deg);
  const double fine = core::deg2rad(cfg.fine_step_deg);
  double score = 0.0;
  double best = 0.0;
  if (est.sun && (est.sun->centre_px - c).norm() > 2.0 * half) {
    const double a_sun = core::alpha_of_pixel(est.sun->centre_px, c.x(), c.y());
    const double range = core::deg2rad(cfg.sun_prior_range_deg);
    best = sweep_best(cands_, c, a_sun - range, a_sun + range, fine, half, &score);
    if (score <= 0.0) best = a_sun;
    est.found = true;
    est.used_sun_prior = true;
  } else {
    best = sweep_best(cands_, c, 0.0, core::kPi - 1e-9, coarse, half, &score);
    best = sweep_best(cands_, c, best - coarse, best + coarse, fine, half, &score);
    est.found = score > 0.0;
  }
  est.alpha_rad = best;
  est.score = score;
  return est;
}

DirectionEstimate ImageDirectionSearch::search_near(const cv::Mat& image, const Eigen::Vector2d& c,
                                                    const FlareConfig& cfg, double window_width_px,
                                                    double alpha_center_rad, double range_rad) {
  DirectionEstimate est;
  extract_global(image, cfg, est);
  const double half = 0.5 * window_width_px;
  const double coarse = std::min(core::deg2rad(cfg.coarse_step_deg), range_rad);
  const double fine = core::deg2rad(cfg.fine_step_deg);
  double score = 0.0;
  double best = sweep_best(cands_, c, alpha_center_rad - range_rad, alpha_center_rad + range_rad,
                           coarse, half, &score);
  best = sweep_best(cands_, c, best - coarse, best + coarse, fine, half, &score);
  est.alpha_rad = core::wrap_line_angle(best);
  est.score = score;
  est.found = score > 0.0;
  return est;
}

}  // namespace aotrack::flare
