#include "detectors/differencing_detector.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "detectors/detection_util.h"
#include "detectors/infinite_homography.h"

namespace aotrack::detectors {

namespace {

// Element-wise kernels with non-aliasing pointers, so that the compiler vectorises them
// (uint8_t stores may alias anything otherwise).
void max_min_into(std::uint8_t* __restrict mx, std::uint8_t* __restrict mn,
                  const std::uint8_t* __restrict a, int n) {
  for (int x = 0; x < n; ++x) {
    mx[x] = std::max(mx[x], a[x]);
    mn[x] = std::min(mn[x], a[x]);
  }
}

void max_min_shifted(std::uint8_t* __restrict hmx, std::uint8_t* __restrict hmn,
                     const std::uint8_t* __restrict vmx, const std::uint8_t* __restrict vmn,
                     int n) {
  for (int x = 0; x < n; ++x) {
    hmx[x] = std::max(hmx[x], vmx[x]);
    hmn[x] = std::min(hmn[x], vmn[x]);
  }
}

void responses(const std::uint8_t* __restrict c, const std::uint8_t* __restrict p,
               const std::uint8_t* __restrict hmax, const std::uint8_t* __restrict hmin,
               const std::uint8_t* __restrict ok, std::uint8_t bmask, std::uint8_t dmask,
               std::uint8_t* __restrict ad, std::uint8_t* __restrict br,
               std::uint8_t* __restrict dk, std::uint8_t* __restrict rs, int n) {
  for (int x = 0; x < n; ++x) {
    const std::uint8_t iv = c[x];
    const std::uint8_t pv = p[x];
    ad[x] = static_cast<std::uint8_t>(std::max(iv, pv) - std::min(iv, pv));
    const std::uint8_t b = static_cast<std::uint8_t>(
        (static_cast<std::uint8_t>(std::max(iv, hmax[x]) - hmax[x])) & ok[x] & bmask);
    const std::uint8_t d = static_cast<std::uint8_t>(
        (static_cast<std::uint8_t>(hmin[x] - std::min(iv, hmin[x]))) & ok[x] & dmask);
    br[x] = b;
    dk[x] = d;
    rs[x] = std::max(b, d);
  }
}

}  // namespace

void min_max_difference(const cv::Mat& cur, const cv::Mat& prev, const cv::Mat& valid, int r,
                        int y0, int y1, bool want_bright, bool want_dark, cv::Mat& absdiff,
                        cv::Mat& bright, cv::Mat& dark, cv::Mat& response,
                        std::vector<std::uint8_t>& rows) {
  const int w = cur.cols;
  const int h = cur.rows;
  rows.resize(static_cast<std::size_t>(4 * w));
  std::uint8_t* vmax = rows.data();
  std::uint8_t* vmin = vmax + w;
  std::uint8_t* hmax = vmin + w;
  std::uint8_t* hmin = hmax + w;
  const std::uint8_t bmask = want_bright ? 0xFF : 0;
  const std::uint8_t dmask = want_dark ? 0xFF : 0;
  for (int y = y0; y < y1; ++y) {
    // Max and min over the rows y - r .. y + r that exist, then over the columns x - r .. x + r
    // that exist (values outside the frame never win, as in cv::dilate / cv::erode).
    const std::uint8_t* p0 = prev.ptr<std::uint8_t>(y);
    std::memcpy(vmax, p0, static_cast<std::size_t>(w));
    std::memcpy(vmin, p0, static_cast<std::size_t>(w));
    for (int k = std::max(0, y - r); k <= std::min(h - 1, y + r); ++k) {
      if (k != y) max_min_into(vmax, vmin, prev.ptr<std::uint8_t>(k), w);
    }
    std::memcpy(hmax, vmax, static_cast<std::size_t>(w));
    std::memcpy(hmin, vmin, static_cast<std::size_t>(w));
    for (int d = 1; d <= r && d < w; ++d) {
      max_min_shifted(hmax, hmin, vmax + d, vmin + d, w - d);
      max_min_shifted(hmax + d, hmin + d, vmax, vmin, w - d);
    }
    responses(cur.ptr<std::uint8_t>(y), p0, hmax, hmin, valid.ptr<std::uint8_t>(y), bmask, dmask,
              absdiff.ptr<std::uint8_t>(y), bright.ptr<std::uint8_t>(y), dark.ptr<std::uint8_t>(y),
              response.ptr<std::uint8_t>(y), w);
  }
}

DifferencingDetector::DifferencingDetector(const DifferencingParams& params) : params_(params) {
  if (params.flare_margin_px > 0) {
    const int s = 2 * params.flare_margin_px + 1;
    margin_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(s, s));
  }
}

void DifferencingDetector::fill_flares(const DiffFrame& current, const DiffFrame& previous,
                                       const Eigen::Matrix3d& H, DifferencingReport& report,
                                       DifferencingState& st) const {
  const cv::Mat& cur = current.image;
  const cv::Size size = cur.size();
  const double total = static_cast<double>(cur.total());
  if (!current.flare_mask.empty() || !previous.flare_mask.empty()) {
    st.fill.create(size, CV_8UC1);
    if (current.flare_mask.empty()) {
      st.fill.setTo(0);
    } else {
      cv::compare(current.flare_mask, 0, st.fill, cv::CMP_NE);
    }
    if (!previous.flare_mask.empty()) {
      block_warp_mask(previous.flare_mask, H, report.warp, st.fill_prev);
      st.fill.setTo(255, st.fill_prev);
    }
    const cv::Rect rows = nonzero_rows(st.fill);
    if (!rows.empty() && !margin_kernel_.empty()) {
      const int m = params_.flare_margin_px;
      const cv::Rect grown = cv::Rect(0, rows.y - m, size.width, rows.height + 2 * m) &
                             cv::Rect(0, 0, size.width, size.height);
      // The band holds every flare row plus the margin, so the rows outside it are zero and the
      // band can be dilated in isolation (fill_prev is free by now and serves as the copy).
      st.fill_prev.create(size, CV_8UC1);
      cv::Mat band = st.fill_prev(grown);
      st.fill(grown).copyTo(band);
      cv::Mat dst = st.fill(grown);
      cv::dilate(band, dst, margin_kernel_, cv::Point(-1, -1), 1,
                 cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::morphologyDefaultBorderValue());
    }
    if (!rows.empty()) {
      cur.copyTo(st.warped, st.fill);
      st.valid.setTo(0, st.fill);
      report.flare_filled_fraction = cv::countNonZero(st.fill) / total;
    }
  }
}

core::Result<DifferencingReport> DifferencingDetector::detect(
    const DiffFrame& current, const DiffFrame& previous, const core::CameraModel& camera,
    const Eigen::Matrix3d& R_current_previous, DifferencingState& st,
    std::vector<core::Detection>& out) const {
  out.clear();
  const cv::Mat& cur = current.image;
  for (const std::string& e :
       {check_frame(cur, camera, "differencing detector: current image"),
        check_frame(previous.image, camera, "differencing detector: previous image"),
        check_mask(current.flare_mask, cur, "differencing detector: current flare mask"),
        check_mask(previous.flare_mask, cur, "differencing detector: previous flare mask"),
        check_mask(current.sky_mask, cur, "differencing detector: sky mask")}) {
    if (!e.empty()) return core::Error{e};
  }
  DifferencingReport report;
  const cv::Size size = cur.size();
  const double total = static_cast<double>(cur.total());

  // 1. Registration and warp.
  const Eigen::Matrix3d H_imu = infinite_homography(camera, R_current_previous);
  const bool masked = params_.register_outside_flares;
  const RegistrationFrames frames{cur,
                                  current.id,
                                  previous.image,
                                  previous.id,
                                  masked ? current.flare_mask : cv::Mat(),
                                  masked ? previous.flare_mask : cv::Mat(),
                                  current.sky_mask};
  report.registration = st.registration.refine(frames, H_imu, camera.K(), params_.registration);
  const Eigen::Matrix3d& H = report.registration.H;
  report.warp = plan_block_warp(H, size, params_.registration.max_block_error_px);
  block_warp(previous.image, cur, H, report.warp, st.warped, st.valid);

  // 2. Flares: fill both frames' flare regions with the same content.
  fill_flares(current, previous, H, report, st);

  // 3. Differences, in row bands: one fused pass per band (absolute difference, the min-max
  // responses, their maximum for the response-based noise estimate).
  st.absdiff.create(size, CV_8UC1);
  st.bright.create(size, CV_8UC1);
  st.dark.create(size, CV_8UC1);
  st.envelope.create(size, CV_8UC1);
  const int bands = std::max(1, size.height / 128);
  if (static_cast<int>(st.rows.size()) < bands) st.rows.resize(static_cast<std::size_t>(bands));
  oneapi::tbb::parallel_for(0, bands, [&](int i) {
    const int a = static_cast<int>(static_cast<long long>(size.height) * i / bands);
    const int b = static_cast<int>(static_cast<long long>(size.height) * (i + 1) / bands);
    min_max_difference(cur, st.warped, st.valid, params_.tolerance_px, a, b, params_.detect_bright,
                       params_.detect_dark, st.absdiff, st.bright, st.dark, st.envelope,
                       st.rows[static_cast<std::size_t>(i)]);
  });
  report.valid_fraction = cv::countNonZero(st.valid) / total;

  // 4. Noise per tile (sky and ground apart when a sky mask is given), 5. blobs.
  const cv::Rect all(0, 0, size.width, size.height);
  const std::array<double, 2> factors = current.sky_mask.empty()
                                            ? std::array<double, 2>{1.0, 1.0}
                                            : std::array<double, 2>{params_.ground_factor, 1.0};
  st.noise.estimate(st.absdiff, st.valid, current.sky_mask, all, params_.noise,
                    NoiseModel::kAbsoluteDifference, factors);
  if (params_.response_k_sigma > 0) {
    TileNoiseParams rp = params_.noise;
    rp.k_sigma = params_.response_k_sigma;
    st.noise_response.estimate(st.envelope, st.valid, current.sky_mask, all, rp,
                               NoiseModel::kUpperTail, factors);
    report.tiles_raised = st.noise.raise_thresholds(st.noise_response);
  }
  st.blobs.begin(size);
  if (params_.detect_bright) {
    st.blobs.add(st.bright, current.sky_mask, st.noise, params_.blobs, core::Polarity::kBright);
  }
  if (params_.detect_dark) {
    st.blobs.add(st.dark, current.sky_mask, st.noise, params_.blobs, core::Polarity::kDark);
  }
  const std::vector<Blob>& blobs = st.blobs.finish(params_.blobs);
  report.counts = st.blobs.counts();
  for (const Blob& b : blobs) {
    core::Detection d = detection_from_blob(b, camera, core::DetectorId::kDifferencing);
    if (in_mask(current.flare_mask, d)) {
      ++report.removed_by_flare_mask;
      continue;
    }
    if (params_.min_structure_ratio > 0) {
      const int range =
          local_range(st.warped, st.valid, b.peak_x, b.peak_y, std::max(1, params_.tolerance_px));
      if (d.contrast < params_.min_structure_ratio * range) {
        ++report.rejected_structure;
        continue;
      }
    }
    out.push_back(d);
  }
  report.detections = static_cast<int>(out.size());
  return report;
}

}  // namespace aotrack::detectors
