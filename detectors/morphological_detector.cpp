#include "detectors/morphological_detector.h"

#include <algorithm>

#include "detectors/ground_tether.h"

namespace aotrack::detectors {
namespace {

int strip_count(int configured, int rows) {
  return configured > 0 ? configured : std::max(1, rows / 128);
}

// The full-width band of rows within `margin` of a row that holds both zero and non-zero
// pixels, or of a change between an all-zero and an all-non-zero row; empty when none.
cv::Rect mixed_rows(const cv::Mat& mask, int margin) {
  int first = -1;
  int last = -1;
  int prev_kind = -1;  // 0 all zero, 1 all set, 2 mixed
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* r = mask.ptr<std::uint8_t>(y);
    std::uint8_t any = 0;
    std::uint8_t all = 0xFF;
    for (int x = 0; x < mask.cols; ++x) {
      any |= r[x];
      all &= r[x];
    }
    const int kind = all != 0 ? 1 : (any != 0 ? 2 : 0);
    if (kind == 2 || (prev_kind >= 0 && kind != prev_kind)) {
      if (first < 0) first = y - (kind == 2 ? 0 : 1);
      last = y;
    }
    prev_kind = kind;
  }
  if (first < 0) return {};
  const int y0 = std::max(0, first - margin);
  const int y1 = std::min(mask.rows, last + margin + 1);
  return {0, y0, mask.cols, y1 - y0};
}

std::array<cv::Mat, 2> line_pair(const StructuringElement& e) {
  if (e.shape != ElementShape::kLinePair) return {};
  return {cv::getStructuringElement(cv::MORPH_RECT, cv::Size(e.width_px, 1)),
          cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, e.height_px))};
}

// The top-hat `op` of `image` with an element or, when `lines` is set, its line pair.
void top_hat(StripMorphology& morph, const cv::Mat& image, cv::Mat& dst, int op,
             const cv::Mat& kernel, const std::array<cv::Mat, 2>& lines, int strips,
             const cv::Rect& region) {
  if (lines[0].empty()) {
    morph.apply(image, dst, op, kernel, strips, region);
  } else {
    morph.apply_line_pair(image, dst, op, lines[0], lines[1], strips, region);
  }
}

// The largest grey-level step between neighbouring pixels (across rows or columns) inside the
// box [DN]: an object's outline is sharp, a darker patch of cloud fades out over many pixels.
double max_step_in(const cv::Mat& image, const core::PixelBox& box) {
  const cv::Rect r = cv::Rect(box.x, box.y, box.width, box.height) &
                     cv::Rect(0, 0, image.cols, image.rows);
  int best = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    const std::uint8_t* below = y + 1 < image.rows ? image.ptr<std::uint8_t>(y + 1) : nullptr;
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (x + 1 < image.cols) best = std::max(best, std::abs(row[x + 1] - row[x]));
      if (below != nullptr) best = std::max(best, std::abs(below[x] - row[x]));
    }
  }
  return best;
}

// A blob of a level downsampled by `f`, in full-resolution pixels (each coarse pixel covers
// f x f of them; its centre is at f x + (f - 1) / 2).
Blob upscaled(const Blob& b, int f) {
  Blob u = b;
  u.box = core::PixelBox{b.box.x * f, b.box.y * f, b.box.width * f, b.box.height * f};
  u.area_px = b.area_px * f * f;
  u.peak_x = b.peak_x * f + (f - 1) / 2;
  u.peak_y = b.peak_y * f + (f - 1) / 2;
  const double half = 0.5 * (f - 1);
  u.sum_wx = f * b.sum_wx + half * b.sum_w;
  u.sum_wy = f * b.sum_wy + half * b.sum_w;
  return u;
}

}  // namespace

MorphologicalDetector::MorphologicalDetector(const MorphologicalParams& params)
    : params_(params),
      close_kernel_(make_structuring_element(params.close_element)),
      open_kernel_(make_structuring_element(params.open_element)),
      close_lines_(line_pair(params.close_element)),
      open_lines_(line_pair(params.open_element)) {
  if (params.sky_margin_px > 0) {
    const int s = 2 * params.sky_margin_px + 1;
    margin_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(s, s));
  }
}

core::Result<MorphologicalReport> MorphologicalDetector::detect(
    const cv::Mat& image, const cv::Mat& sky_mask, const cv::Mat& flare_mask,
    const core::CameraModel& camera, MorphologicalState& st,
    std::vector<core::Detection>& out) const {
  out.clear();
  for (const std::string& e :
       {check_frame(image, camera, "morphological detector: image"),
        check_mask(sky_mask, image, "morphological detector: sky mask"),
        check_mask(flare_mask, image, "morphological detector: flare mask")}) {
    if (!e.empty()) return core::Error{e};
  }
  MorphologicalReport report;
  detect_level(image, sky_mask, flare_mask, camera, 1, 0, st, out, report);

  // Coarse levels, each from the one before: area-averaged grey levels, sky where all of a
  // coarse pixel is sky, flare where any of it is.
  const int element = std::max({close_kernel_.cols, close_kernel_.rows, open_kernel_.cols,
                                open_kernel_.rows});
  const int min_box = static_cast<int>(0.5 * params_.max_size_factor * element);
  if (params_.pyramid_levels > 0 && static_cast<int>(st.levels.size()) < params_.pyramid_levels) {
    st.levels.resize(static_cast<std::size_t>(params_.pyramid_levels));
  }
  const cv::Mat* prev_image = &image;
  const cv::Mat* prev_sky = &sky_mask;
  const cv::Mat* prev_flare = &flare_mask;
  for (int l = 1; l <= params_.pyramid_levels; ++l) {
    const int scale = 1 << l;
    if (image.cols / scale < 8 * element || image.rows / scale < 4 * element) break;
    MorphologicalLevel& lv = st.levels[static_cast<std::size_t>(l - 1)];
    if (!lv.state) lv.state = std::make_unique<MorphologicalState>();
    const cv::Size size(prev_image->cols / 2, prev_image->rows / 2);
    cv::resize(*prev_image, lv.image, size, 0, 0, cv::INTER_AREA);
    if (prev_sky->empty()) {
      lv.sky.release();
    } else {
      cv::resize(*prev_sky, lv.sky, size, 0, 0, cv::INTER_AREA);
      cv::compare(lv.sky, 255, lv.sky, cv::CMP_GE);
    }
    if (prev_flare->empty()) {
      lv.flare.release();
    } else {
      cv::resize(*prev_flare, lv.flare, size, 0, 0, cv::INTER_AREA);
      cv::compare(lv.flare, 0, lv.flare, cv::CMP_GT);
    }
    const std::size_t finer = out.size();
    MorphologicalReport level_report;
    detect_level(lv.image, lv.sky, lv.flare, camera, scale, min_box, *lv.state, out,
                 level_report);
    ++report.levels_run;
    // The coarse levels' rejections count with the full resolution's.
    report.removed_by_flare_mask += level_report.removed_by_flare_mask;
    report.rejected_clutter += level_report.rejected_clutter;
    report.rejected_size += level_report.rejected_size;
    report.rejected_isolation += level_report.rejected_isolation;
    report.rejected_tethered += level_report.rejected_tethered;
    report.rejected_diffuse += level_report.rejected_diffuse;
    // A coarse detection is an object larger than the finer levels could take whole: the finer
    // detections whose centroid lies in its box are its pieces (a wing, a rotor) and give way.
    const auto inside = [](const core::Detection& d, const core::PixelBox& b) {
      return d.centroid_px.x() >= b.x && d.centroid_px.x() < b.x + b.width &&
             d.centroid_px.y() >= b.y && d.centroid_px.y() < b.y + b.height;
    };
    std::vector<char> piece(finer, 0);
    for (std::size_t i = finer; i < out.size(); ++i) {
      for (std::size_t j = 0; j < finer; ++j) piece[j] = piece[j] || inside(out[j], out[i].box);
    }
    std::size_t kept = 0;
    for (std::size_t j = 0; j < out.size(); ++j) {
      if (j < finer && piece[j]) {
        ++report.coarse_replaced;
        continue;
      }
      out[kept++] = out[j];
    }
    report.coarse_detections += static_cast<int>(out.size() - finer);
    out.resize(kept);
    prev_image = &lv.image;
    prev_sky = &lv.sky;
    prev_flare = &lv.flare;
  }
  report.detections = static_cast<int>(out.size());
  return report;
}

void MorphologicalDetector::detect_level(const cv::Mat& image, const cv::Mat& sky_mask,
                                         const cv::Mat& flare_mask,
                                         const core::CameraModel& camera, int scale, int min_box,
                                         MorphologicalState& st,
                                         std::vector<core::Detection>& out,
                                         MorphologicalReport& report) const {
  // A coarse level sees a large object whole: its components are not merged with neighbours
  // (which would join a chain of small ghosts or cloud specks into one large "object").
  BlobParams blob_params = params_.blobs;
  if (scale > 1) blob_params.merge_radius_px = 0.0;
  TetherParams tether = params_.tether;
  tether.max_drop_px = std::max(1, tether.max_drop_px / scale);
  // Searched pixels: sky, shrunk by the margin, minus the flare mask.
  if (sky_mask.empty()) {
    st.valid.create(image.size(), CV_8UC1);
    st.valid.setTo(255);
  } else {
    cv::compare(sky_mask, 0, st.valid, cv::CMP_NE);
    if (!margin_kernel_.empty()) {
      // Only rows near a sky / non-sky boundary change under the erosion (whole-sky rows stay
      // sky: the frame's edge does not erode); erode that band from a copy of it and of the
      // rows the element reaches around it.
      const cv::Rect band = mixed_rows(st.valid, params_.sky_margin_px);
      if (!band.empty()) {
        const int h = margin_kernel_.rows / 2;
        const cv::Rect read = cv::Rect(0, band.y - h, image.cols, band.height + 2 * h) &
                              cv::Rect(0, 0, image.cols, image.rows);
        st.scratch.create(image.size(), CV_8UC1);
        st.valid(read).copyTo(st.scratch(read));
        st.morph.apply(st.scratch, st.valid, cv::MORPH_ERODE, margin_kernel_,
                       strip_count(params_.strips, band.height), band);
      }
    }
  }
  if (!flare_mask.empty()) st.valid.setTo(0, flare_mask);
  // The frame's edge: the element is cut off there, so edge-cut structures look small.
  const int bx = std::min(image.cols, std::max(close_kernel_.cols, open_kernel_.cols) / 2);
  const int by = std::min(image.rows, std::max(close_kernel_.rows, open_kernel_.rows) / 2);
  st.valid.colRange(0, bx).setTo(0);
  st.valid.colRange(image.cols - bx, image.cols).setTo(0);
  st.valid.rowRange(0, by).setTo(0);
  st.valid.rowRange(image.rows - by, image.rows).setTo(0);
  const cv::Rect region = nonzero_rows(st.valid);
  report.searched = region;
  report.sky_fraction =
      region.empty() ? 0.0
                     : cv::countNonZero(st.valid(region)) / static_cast<double>(image.total());

  st.blobs.begin(image.size());
  if (!region.empty()) {
    const int strips = strip_count(params_.strips, region.height);
    if (params_.detect_dark) {
      top_hat(st.morph, image, st.black, cv::MORPH_BLACKHAT, close_kernel_, close_lines_, strips,
              region);
      cv::Mat b = st.black(region);
      cv::bitwise_and(b, st.valid(region), b);
      st.noise_black.estimate(st.black, st.valid, cv::Mat(), region, params_.noise,
                              NoiseModel::kUpperTail);
      st.blobs.add(st.black, cv::Mat(), st.noise_black, blob_params, core::Polarity::kDark);
      report.dark = st.blobs.counts();
    }
    if (params_.detect_bright && (scale == 1 || params_.pyramid_bright)) {
      top_hat(st.morph, image, st.white, cv::MORPH_TOPHAT, open_kernel_, open_lines_, strips,
              region);
      cv::Mat w = st.white(region);
      cv::bitwise_and(w, st.valid(region), w);
      st.noise_white.estimate(st.white, st.valid, cv::Mat(), region, params_.noise,
                              NoiseModel::kUpperTail);
      const BlobCounts before = st.blobs.counts();
      st.blobs.add(st.white, cv::Mat(), st.noise_white, blob_params, core::Polarity::kBright);
      const BlobCounts& after = st.blobs.counts();
      report.bright.candidates = after.candidates - before.candidates;
      report.bright.clutter_pixels = after.clutter_pixels - before.clutter_pixels;
      report.bright.clutter_tiles = after.clutter_tiles - before.clutter_tiles;
      report.bright.components = after.components - before.components;
    }
  }
  const std::vector<Blob>& blobs = st.blobs.finish(blob_params);
  // Coarse levels: the searched sky's low quantile, below which a large dark object must reach
  // (a gap between bright clouds shows the sky itself: no darker than it).
  double sky_low = -1.0;
  if (scale > 1 && params_.pyramid_dark_sky_quantile > 0 && !region.empty()) {
    sky_low = quantile_in(image, st.valid, region, params_.pyramid_dark_sky_quantile,
                          st.ring_hist);
  }
  // Grouping counts belong to both responses together; they are reported with the dark ones.
  report.dark.rejected_shape = st.blobs.counts().rejected_shape;
  report.dark.dropped_over_max = st.blobs.counts().dropped_over_max;
  for (const Blob& b : blobs) {
    if (std::max(b.box.width, b.box.height) <= min_box) continue;  // a finer level's size
    core::Detection d = detection_from_blob(b, camera, core::DetectorId::kMorphological);
    if (in_mask(flare_mask, d)) {
      ++report.removed_by_flare_mask;
      continue;
    }
    if (params_.max_size_factor > 0) {
      const cv::Mat& k = b.polarity == core::Polarity::kDark ? close_kernel_ : open_kernel_;
      if (b.box.width > params_.max_size_factor * k.cols ||
          b.box.height > params_.max_size_factor * k.rows) {
        ++report.rejected_size;
        continue;
      }
    }
    if (params_.min_peak_fraction > 0) {
      const int g = params_.isolation_margin_px;
      const cv::Rect window(b.box.x - g, b.box.y - g, b.box.width + 2 * g, b.box.height + 2 * g);
      // On a coarse level a dark object is large and has bright structure of its own (a glint
      // on a canopy, a lit rotor): the range runs from its darkest pixel to the window's 90 %
      // point, the sky around it, not to that glint.
      double range = range_in(image, st.valid, window);
      if (scale > 1 && b.polarity == core::Polarity::kDark) {
        const double high = quantile_in(image, st.valid, window, 0.9, st.ring_hist);
        const int darkest = extreme_in(image, st.valid, window, true);
        if (high >= 0 && darkest >= 0) range = std::max(0.0, high - darkest);
      }
      if (d.contrast < params_.min_peak_fraction * range) {
        ++report.rejected_isolation;
        continue;
      }
    }
    if (params_.min_clutter_ratio > 0) {
      const double spread = ring_spread(image, st.valid, b.box, params_.clutter_gap_px,
                                        params_.clutter_ring_px, st.ring_hist);
      if (spread > 0 && d.contrast < params_.min_clutter_ratio * spread) {
        ++report.rejected_clutter;
        continue;
      }
    }
    if (sky_low >= 0 && b.polarity == core::Polarity::kDark) {
      const cv::Rect box(b.box.x, b.box.y, b.box.width, b.box.height);
      const int darkest = extreme_in(image, st.valid, box, true);
      if (darkest < 0 || darkest >= sky_low) {
        ++report.rejected_diffuse;
        continue;
      }
    }
    if (scale > 1 && params_.pyramid_min_edge_ratio > 0 &&
        max_step_in(image, b.box) < params_.pyramid_min_edge_ratio * d.contrast) {
      ++report.rejected_diffuse;
      continue;
    }
    if (params_.reject_tethered && tethered_to_ground(image, sky_mask, d, tether)) {
      ++report.rejected_tethered;
      continue;
    }
    out.push_back(scale == 1 ? d
                             : detection_from_blob(upscaled(b, scale), camera,
                                                   core::DetectorId::kMorphological));
  }
}

}  // namespace aotrack::detectors
