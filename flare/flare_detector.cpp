#include "flare/flare_detector.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/angles.h"

namespace aotrack::flare {

namespace {

std::optional<core::Error> check_image(const cv::Mat& image, const core::CameraModel& camera) {
  if (image.empty()) return core::Error{"flare: empty image"};
  if (image.type() != CV_8UC1) {
    return core::Error{"flare: image must be 8-bit single channel (CV_8UC1), got type " +
                       std::to_string(image.type())};
  }
  if (const std::string size = core::check_image_size(image.cols, image.rows); !size.empty()) {
    return core::Error{"flare: " + size};
  }
  const auto& k = camera.intrinsics();
  if (image.cols != k.width || image.rows != k.height) {
    std::ostringstream s;
    s << "flare: image is " << image.cols << "x" << image.rows << " but the camera model is "
      << k.width << "x" << k.height;
    return core::Error{s.str()};
  }
  return std::nullopt;
}

// The image's `box` (origin and size multiples of `coarsest`, a power of two) halved down to
// 1/coarsest into levels[0] (1/2), levels[1] (1/4), ...; returns the number of levels. Only the
// columns of `win` in each band of rows are halved (plus a margin of `coarsest` px) when the
// line is not near-horizontal, so that a diagonal window does not halve the whole box; level
// pixels outside are left as they were and are never read by the window's strip.
int halve_window_region(const cv::Mat& image, const FlareWindow& win, const cv::Rect& box,
                        int coarsest, std::array<ScratchBuffer, 4>& levels) {
  int n_levels = 0;
  for (int f = 2; f <= coarsest; f *= 2, ++n_levels) {
    levels[static_cast<std::size_t>(n_levels)].view(box.height / f, box.width / f, CV_8UC1);
  }
  const Eigen::Vector2d n = win.normal();
  const int band_rows = 8 * coarsest;
  for (int yb = box.y; yb < box.y + box.height; yb += band_rows) {
    const int ye = std::min(box.y + box.height, yb + band_rows);
    int xb = box.x;
    int xe = box.x + box.width;
    if (std::abs(n.x()) > 0.3) {
      double lo = 1e300;
      double hi = -1e300;
      for (const double y : {yb - 0.5, ye - 0.5}) {
        for (const double r : {-0.5 * win.width_px, 0.5 * win.width_px}) {
          const double x = win.c.x() + (r - n.y() * (y - win.c.y())) / n.x();
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      }
      xb = std::max(
          box.x,
          (static_cast<int>(std::floor(lo)) - coarsest - box.x) / coarsest * coarsest + box.x);
      xe = std::min(
          box.x + box.width,
          (static_cast<int>(std::ceil(hi)) + 2 * coarsest - box.x) / coarsest * coarsest + box.x);
      if (xe - xb < coarsest) continue;
    }
    cv::Mat src = image(cv::Rect(xb, yb, xe - xb, ye - yb));
    int level = 0;
    for (int f = 2; f <= coarsest; f *= 2, ++level) {
      cv::Mat& whole = levels[static_cast<std::size_t>(level)].view();
      cv::Mat dst = whole(cv::Rect((xb - box.x) / f, (yb - box.y) / f, src.cols / 2, src.rows / 2));
      cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_AREA);
      src = dst;
    }
  }
  return n_levels;
}

}  // namespace

core::Result<FlareDetector> FlareDetector::create(const FlareConfig& cfg) {
  const std::vector<std::string> errors = cfg.validate();
  if (!errors.empty()) {
    std::string msg = "flare config:";
    for (const auto& e : errors) msg += " " + e + ";";
    msg.pop_back();
    return core::Error{msg};
  }
  return FlareDetector(cfg);
}

core::Result<FlareResult> FlareDetector::detect(const cv::Mat& image,
                                                const core::CameraModel& camera,
                                                const std::optional<SunInCamera>& sun,
                                                FlareVerifier* verifier) {
  if (auto err = check_image(image, camera)) return *err;
  const auto& k = camera.intrinsics();
  const Eigen::Vector2d c(k.cx, k.cy);
  const double w = cfg_.scaled(cfg_.window_width_px, image.cols);
  double alpha0 = 0.0;
  FlareMethod method = FlareMethod::kImage;
  SunHint hint;
  std::optional<double> outside_deg;
  bool sun_observed = false;
  if (sun) {
    alpha0 = sun->line.alpha_rad;
    method = FlareMethod::kSun;
    outside_deg = core::rad2deg(camera.angle_outside_fov(sun->dir_cam));
    if (*outside_deg > cfg_.max_sun_outside_fov_deg) {
      FlareResult r = new_result(image, camera, alpha0, method);
      r.searched = false;
      r.sun_outside_fov_deg = outside_deg;
      if (verifier != nullptr) verifier->reset();
      return r;
    }
    // A sun image farther than ~20 focal lengths (within ~3 deg of 90 deg off axis) is a poor
    // reference for m; the side is enough then.
    if (!sun->image.behind && (sun->image.pixel - c).norm() < 20.0 * k.fx) {
      hint.px = sun->image.pixel;
    }
    hint.side = sun->line.side == core::LineSide::kNegative   ? -1
                : sun->line.side == core::LineSide::kPositive ? 1
                                                              : 0;
    if (hint.px && cfg_.sun_snap_deg > 0.0) {
      const double radius = k.fx * std::tan(core::deg2rad(cfg_.sun_snap_deg));
      const Eigen::Vector2d& p = *hint.px;
      const bool near_frame = p.x() > -radius && p.y() > -radius && p.x() < image.cols + radius &&
                              p.y() < image.rows + radius;
      if (near_frame) {
        if (const auto blob = search_.find_sun_near(image, p, radius, cfg_)) {
          hint.px = blob->centre_px;
          hint.radius_px = blob->radius_px;
          alpha0 = core::alpha_of_pixel(blob->centre_px, c.x(), c.y());
          sun_observed = true;
        }
      }
    }
  } else {
    const DirectionEstimate est = search_.search(image, c, cfg_, w);
    const bool light_source =
        est.sun && est.sun->area_px >= cfg_.scaled_area(cfg_.light_source_min_area_px, image.cols);
    if (cfg_.image_needs_light_source && !light_source) {
      // No sun in the frame: whatever lies on a line here is not a ghost.
      FlareResult r = new_result(image, camera, est.alpha_rad, FlareMethod::kImage);
      r.searched = false;
      r.no_light_source = true;
      if (verifier != nullptr) verifier->reset();
      return r;
    }
    alpha0 = est.alpha_rad;
    method = est.used_sun_prior ? FlareMethod::kSunInFrame : FlareMethod::kImage;
    if (est.sun) {
      hint.px = est.sun->centre_px;
      hint.radius_px = est.sun->radius_px;
    }
  }
  auto r = refine_from(image, camera, alpha0, method, hint, verifier);
  if (r) {
    r->sun_outside_fov_deg = outside_deg;
    r->sun_observed = sun_observed;
  }
  return r;
}

FlareResult FlareDetector::new_result(const cv::Mat& image, const core::CameraModel& camera,
                                      double alpha0_rad, FlareMethod method) const {
  const auto& k = camera.intrinsics();
  FlareResult r;
  r.method = method;
  r.principal_point_px = {k.cx, k.cy};
  r.window_width_px = cfg_.scaled(cfg_.window_width_px, image.cols);
  r.alpha_initial_rad = r.alpha_rad = core::wrap_line_angle(alpha0_rad);
  r.mask.width = image.cols;
  r.mask.height = image.rows;
  return r;
}

double FlareDetector::reject_near_bright(const SunHint& sun, int image_width) {
  const double margin = cfg_.scaled(cfg_.blooming_margin_px, image_width);
  // The sun: the measured blob, else the saturated exclusion nearest the predicted sun image
  // (the prediction may be off by the attitude error).
  double sun_radius = sun.radius_px;
  std::optional<Eigen::Vector2d> sun_centre = sun.px;
  if (sun.px && sun_radius <= 0.0) {
    double best = 0.1 * image_width;
    for (const auto& d : exclusions_) {
      const double dist = (d.centre_px - *sun.px).norm() - d.radius_px;
      if (d.saturated && dist <= best) {
        best = dist;
        sun_centre = d.centre_px;
        sun_radius = d.radius_px;
      }
    }
  }
  for (auto& cand : cands_) {
    if (cand.reject != RejectReason::kNone) continue;
    if (sun_centre && sun_radius > 0.0 &&
        (cand.centre_px - *sun_centre).norm() <= cfg_.sun_exclusion_factor * sun_radius + margin) {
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
  return sun_radius;
}

void FlareDetector::add_coarse_candidates(const cv::Mat& image, const Eigen::Vector2d& c,
                                          double alpha_rad, double window_width_px,
                                          const SunHint& sun) {
  const int coarsest = cfg_.coarse_factor(image.cols);
  if (coarsest <= 1) return;
  const FlareWindow wide{alpha_rad, c, cfg_.coarse_window_factor * window_width_px, image.cols,
                         image.rows};
  // The wide window's bounding box, aligned to the coarsest factor, halved down to it (OpenCV's
  // area resize is fast for a factor of 2): only that region is read at full resolution.
  cv::Rect box = wide.bounding_box();
  const int x0 = box.x / coarsest * coarsest;
  const int y0 = box.y / coarsest * coarsest;
  box = cv::Rect(x0, y0, (box.x + box.width - x0) / coarsest * coarsest,
                 (box.y + box.height - y0) / coarsest * coarsest);
  if (box.width < 3 * coarsest || box.height < 3 * coarsest) return;
  const int levels = halve_window_region(image, wide, box, coarsest, coarse_levels_);
  const double half = 0.5 * wide.width_px;
  // The same parameters in level pixels at both scales: the areas given at the coarsest, so
  // 4x smaller in image pixels at the finer scale.
  CandidateParams params = CandidateParams::from_config(cfg_, image.cols);
  params.block = cfg_.coarse_block_px;
  params.offset = cfg_.coarse_threshold_offset;
  params.opening = 3;
  params.smooth = 1;  // a level pixel is already an average of f x f image pixels
  params.min_area = cfg_.scaled_area(cfg_.coarse_min_area_px, image.cols) / (coarsest * coarsest);
  params.max_area = cfg_.scaled_area(cfg_.coarse_max_area_px, image.cols) / (coarsest * coarsest);
  // Two scales: the coarsest for the largest ghosts, half of it (when > 1) for the mid-sized
  // ones between it and the full-resolution pass, each with its own size range.
  for (int f = coarsest, level = levels - 1; f >= std::max(2, coarsest / 2); f /= 2, --level) {
    const cv::Mat& L = coarse_levels_[static_cast<std::size_t>(level)].view();
    // Level pixel (i, j) averages image pixels box.tl + f (i, j) .. + f - 1.
    const Eigen::Vector2d origin(box.x + 0.5 * (f - 1), box.y + 0.5 * (f - 1));
    const FlareWindow win{alpha_rad, (c - origin) / f, wide.width_px / f, L.cols, L.rows};
    coarse_strip_.extract(L, win);
    CandidateParams p = params;
    p.sun_disk_min_area /= f * f;  // image px^2 to level px^2
    extractor_.extract(coarse_strip_, p, coarse_cands_, coarse_exclusions_, cfg_.max_elongation);
    for (auto& k : coarse_cands_) {
      k.centre_px = origin + f * k.centre_px;
      k.radius_px *= f;
      k.mask_radius_px *= f;
      k.area_px *= f * f;
    }
    for (auto& e : coarse_exclusions_) {
      e.centre_px = origin + f * e.centre_px;
      e.radius_px *= f;
      e.area_px *= f * f;
    }
    reject_clutter(coarse_cands_, cfg_.scaled(cfg_.clutter_radius_px, image.cols),
                   cfg_.clutter_max_neighbours);
    // The sun and blooming, from both passes' exclusions, for the coarse candidates only (the
    // coarse exclusions, e.g. glint on water merged into large areas, do not reject the
    // full-resolution candidates).
    std::swap(cands_, coarse_cands_);
    const std::size_t n_exclusions = exclusions_.size();
    exclusions_.insert(exclusions_.end(), coarse_exclusions_.begin(), coarse_exclusions_.end());
    reject_near_bright(sun, image.cols);
    exclusions_.resize(n_exclusions);
    std::swap(cands_, coarse_cands_);
    const std::size_t n_before = cands_.size();
    for (const FlareCandidate& k : coarse_cands_) {
      if (k.reject != RejectReason::kNone) continue;
      // A ghost lies whole inside the wide window; a component the window's edges cut (a bright
      // band of sky or haze crossing the line) is not one.
      if (std::abs(wide.offset(k.centre_px)) + k.radius_px > 0.9 * half) continue;
      // Seen already: a candidate of at least half its size within its radius (the small
      // pieces of a faint ghost's rim that the full-resolution pass finds do not count).
      bool seen = false;
      for (std::size_t i = 0; i < n_before && !seen; ++i) {
        const FlareCandidate& q = cands_[i];
        seen = q.reject == RejectReason::kNone && q.radius_px >= 0.5 * k.radius_px &&
               (q.centre_px - k.centre_px).norm() <= k.radius_px;
      }
      if (!seen) cands_.push_back(k);
    }
  }
}

void FlareDetector::measure_rims(const cv::Mat& image) {
  if (cfg_.rim_fit_min_radius_px <= 0.0) return;
  const double min_radius = std::max(6.0, cfg_.scaled(cfg_.rim_fit_min_radius_px, image.cols));
  for (auto& cand : cands_) {
    if (cand.reject != RejectReason::kNone || cand.radius_px < min_radius) continue;
    const auto fit = rim_.fit(image, cand.centre_px, cand.radius_px);
    if (!fit) continue;
    cand.centre_px = fit->centre_px;
    cand.radius_px = fit->radius_px;
    // The circle is the whole ghost; a polygonal aperture's corners reach a little beyond it.
    cand.mask_radius_px = fit->radius_px + 2.0 * fit->rms_px;
    cand.rim_fitted = true;
  }
}

int FlareDetector::fit_passes(const cv::Mat& image, const Eigen::Vector2d& c, double alpha0_rad,
                              const SunHint& sun, FlareResult& r) {
  const CandidateParams params = CandidateParams::from_config(cfg_, image.cols);
  const double huber = cfg_.scaled(cfg_.huber_delta_px, image.cols);
  const double thr = core::deg2rad(cfg_.alpha_threshold_deg);
  const double max_step = core::deg2rad(cfg_.max_step_deg);
  double alpha = core::wrap_line_angle(alpha0_rad);
  FlareWindow win{alpha, c, r.window_width_px, image.cols, image.rows};
  r.converged = false;
  r.iterations = 0;
  int fitted = 0;
  for (int it = 1; it <= cfg_.max_iterations; ++it) {
    win.alpha_rad = alpha;
    strip_.extract(image, win);
    extractor_.extract(strip_, params, cands_, exclusions_, cfg_.max_elongation);
    r.sun_radius_px = reject_near_bright(sun, image.cols);
    reject_clutter(cands_, cfg_.scaled(cfg_.clutter_radius_px, image.cols),
                   cfg_.clutter_max_neighbours);
    r.iterations = it;
    points_.clear();
    for (const auto& cand : cands_) {
      if (cand.reject != RejectReason::kNone) continue;
      const double w = cand.weight * (cand.window_edges == 1 ? cfg_.cut_fit_weight : 1.0);
      if (w > 0.0) points_.push_back({cand.centre_px, w});
    }
    fitted = static_cast<int>(points_.size());
    if (fitted < cfg_.min_fit_candidates) break;
    const LineFitResult fit = fit_line_through_point(points_, c, alpha, huber);
    if (!fit.ok) break;
    // Signed change in (-pi/2, pi/2], limited to max_step.
    double step = core::wrap_line_angle(fit.alpha_rad - alpha);
    if (step > core::kPi / 2) step -= core::kPi;
    step = std::clamp(step, -max_step, max_step);
    alpha = core::wrap_line_angle(alpha + step);
    if (std::abs(step) <= thr) {
      r.converged = true;
      break;
    }
  }
  r.alpha_rad = alpha;
  return fitted;
}

core::Result<FlareResult> FlareDetector::refine_from(const cv::Mat& image,
                                                     const core::CameraModel& camera,
                                                     double alpha0_rad, FlareMethod method,
                                                     const SunHint& sun, FlareVerifier* verifier) {
  if (auto err = check_image(image, camera)) return *err;
  const auto& k = camera.intrinsics();
  FlareResult r = new_result(image, camera, alpha0_rad, method);
  r.sun_px = sun.px;
  const Eigen::Vector2d c = r.principal_point_px;
  const int fitted = fit_passes(image, c, r.alpha_initial_rad, sun, r);
  // Sun path without a converged line: sweep about the prediction (cfg.sun_search_range_deg).
  const bool sun_in_frame = sun.px && sun.px->x() >= 0 && sun.px->y() >= 0 &&
                            sun.px->x() < image.cols && sun.px->y() < image.rows;
  if (method == FlareMethod::kSun && !r.converged && sun_in_frame &&
      cfg_.sun_search_range_deg > 0.0) {
    const DirectionEstimate est =
        search_.search_near(image, c, cfg_, r.window_width_px, r.alpha_initial_rad,
                            core::deg2rad(cfg_.sun_search_range_deg));
    if (est.found) {
      FlareResult wide = r;
      const int n = fit_passes(image, c, est.alpha_rad, sun, wide);
      if (wide.converged && n >= fitted) {
        wide.widened = true;
        wide.iterations += r.iterations;
        r = std::move(wide);
      } else {
        fit_passes(image, c, r.alpha_initial_rad, sun, r);  // its candidates back
      }
    }
  }
  add_coarse_candidates(image, c, r.alpha_rad, r.window_width_px, sun);
  measure_rims(image);
  // The last pass's candidates against the final line.
  const FlareWindow win{r.alpha_rad, c, r.window_width_px, image.cols, image.rows};
  LineFrame line;
  line.c = c;
  line.d = win.dir();
  line.scale_px = k.fx;
  if (sun.px && (*sun.px - c).norm() > 1.0) {
    if (line.d.dot(*sun.px - c) < 0) line.d = -line.d;
    line.scale_px = (*sun.px - c).norm();
  } else if (sun.side < 0) {
    line.d = -line.d;
  }
  const double accept = cfg_.scaled(cfg_.accept_distance_px, image.cols);
  std::vector<FlareCandidate> accepted;
  for (auto& cand : cands_) {
    cand.offset_px = win.offset(cand.centre_px);
    cand.m = line.m(cand.centre_px);
    if (cand.reject == RejectReason::kNone && std::abs(cand.offset_px) > accept) {
      cand.reject = RejectReason::kOffLine;
    }
    if (cand.reject == RejectReason::kNone) accepted.push_back(cand);
  }
  r.candidates = cands_;
  if (verifier != nullptr) {
    r.flares = verifier->update(accepted, line);
  } else if (cfg_.declare_unverified) {
    for (const auto& cand : accepted) {
      Flare f;
      f.centre_px = cand.centre_px;
      f.radius_px = cand.radius_px;
      f.mask_radius_px = cand.mask_radius_px;
      f.m = cand.m;
      f.confidence = 0.3;
      r.flares.push_back(f);
    }
  }
  const double margin = cfg_.scaled(cfg_.mask_margin_px, image.cols);
  for (const auto& f : r.flares) {
    r.mask.discs.push_back({f.centre_px, std::max(f.radius_px, f.mask_radius_px) + margin});
  }
  return r;
}

}  // namespace aotrack::flare
