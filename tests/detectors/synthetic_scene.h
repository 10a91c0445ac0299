#pragma once
// Test helper: small synthetic air-to-air frames drawn directly (no simulator), deterministic
// for a seed. Linear grey levels [DN] of an 8-bit camera:
//  - sky: a vertical gradient plus sensor noise;
//  - clouds: soft bright patches from smoothed random fields (edges give top-hat responses);
//  - terrain: below a (tilted) horizon, darker, textured at several scales;
//  - flares: bright soft discs on a line through the image centre (ghosts);
//  - aircraft: a wing-and-fuselage silhouette rendered at 8x, blurred by a 0.6 px PSF and
//    area-averaged, so sub-pixel and few-pixel targets get the right peak contrast.
// Scenes for the differencing detector are cut from a larger canvas by a homography, so two
// frames differ exactly by a camera rotation (plus optional parallax added to the terrain).

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace aotrack::test {

struct SceneSpec {
  int width = 640;
  int height = 480;
  double sky_top_dn = 150;       // sky at the top row [DN]
  double sky_bottom_dn = 190;    // and at the bottom row
  double noise_sigma_dn = 2.0;   // sensor noise
  bool clouds = false;
  double cloud_dn = 50;          // cloud brightening at full cover
  double cloud_cover = 0.35;     // fraction of the sky under cloud
  bool terrain = false;
  double horizon_row = 0.6;      // horizon at this fraction of the height (centre)
  double horizon_slope = 0.05;   // rows per column
  double terrain_dn = 70;        // mean terrain level
  double terrain_texture_dn = 25;
  unsigned seed = 1;
};

// A soft random field in [0, 1]: uniform noise at a coarse grid, bicubic-upsampled and smoothed.
inline cv::Mat smooth_field(cv::Size size, int cell_px, cv::RNG& rng) {
  cv::Mat small(std::max(2, size.height / cell_px + 2), std::max(2, size.width / cell_px + 2),
                CV_32F);
  rng.fill(small, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat big;
  cv::resize(small, big, cv::Size(small.cols * cell_px, small.rows * cell_px), 0, 0,
             cv::INTER_CUBIC);
  cv::GaussianBlur(big, big, cv::Size(0, 0), cell_px * 0.5);
  cv::Mat f = big(cv::Rect(0, 0, size.width, size.height)).clone();
  cv::normalize(f, f, 0.0, 1.0, cv::NORM_MINMAX);
  return f;
}

// Horizon row at column x.
inline double horizon_at(const SceneSpec& s, double x) {
  return s.horizon_row * s.height + s.horizon_slope * (x - 0.5 * s.width);
}

// The noiseless background (CV_32F) and its sky mask (CV_8U, 255 = sky).
inline void draw_background(const SceneSpec& s, cv::Mat& img, cv::Mat& sky) {
  cv::RNG rng(s.seed);
  img.create(s.height, s.width, CV_32F);
  sky.create(s.height, s.width, CV_8U);
  for (int y = 0; y < s.height; ++y) {
    const double t = static_cast<double>(y) / std::max(1, s.height - 1);
    img.row(y).setTo(s.sky_top_dn + t * (s.sky_bottom_dn - s.sky_top_dn));
  }
  sky.setTo(255);
  if (s.clouds) {
    cv::Mat f = smooth_field(img.size(), 48, rng);
    cv::Mat detail = smooth_field(img.size(), 12, rng);
    const double cut = 1.0 - s.cloud_cover;
    for (int y = 0; y < s.height; ++y) {
      float* r = img.ptr<float>(y);
      const float* fr = f.ptr<float>(y);
      const float* dr = detail.ptr<float>(y);
      for (int x = 0; x < s.width; ++x) {
        const double v = fr[x] + 0.15 * (dr[x] - 0.5);
        const double c = std::clamp((v - cut) / 0.08, 0.0, 1.0);  // soft but sharp-ish edge
        r[x] += static_cast<float>(c * s.cloud_dn);
      }
    }
  }
  if (s.terrain) {
    cv::Mat coarse = smooth_field(img.size(), 40, rng);
    cv::Mat mid = smooth_field(img.size(), 8, rng);
    cv::Mat fine(img.size(), CV_32F);
    rng.fill(fine, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(fine, fine, cv::Size(0, 0), 0.8);
    for (int y = 0; y < s.height; ++y) {
      float* r = img.ptr<float>(y);
      std::uint8_t* m = sky.ptr<std::uint8_t>(y);
      for (int x = 0; x < s.width; ++x) {
        if (y < horizon_at(s, x)) continue;
        const double tex = 0.5 * (coarse.at<float>(y, x) - 0.5) + 0.8 * (mid.at<float>(y, x) - 0.5) +
                           1.2 * (fine.at<float>(y, x) - 0.5);
        r[x] = static_cast<float>(s.terrain_dn + s.terrain_texture_dn * tex);
        m[x] = 0;
      }
    }
  }
}

// Adds a soft bright disc (a flare ghost) to a CV_32F image.
inline void draw_flare(cv::Mat& img, cv::Point2d c, double radius_px, double peak_dn) {
  const int r = static_cast<int>(std::ceil(radius_px * 1.6)) + 1;
  for (int y = std::max(0, static_cast<int>(c.y) - r);
       y <= std::min(img.rows - 1, static_cast<int>(c.y) + r); ++y) {
    float* row = img.ptr<float>(y);
    for (int x = std::max(0, static_cast<int>(c.x) - r);
         x <= std::min(img.cols - 1, static_cast<int>(c.x) + r); ++x) {
      const double d = std::hypot(x - c.x, y - c.y) / radius_px;
      const double v = d < 1.0 ? 1.0 - 0.3 * d * d : std::exp(-8.0 * (d - 1.0) * (d - 1.0)) * 0.7;
      row[x] += static_cast<float>(peak_dn * v);
    }
  }
}

// Flare ghosts on the line through the image centre at angle alpha (rad, counter-clockwise as
// displayed), at the given signed distances from the centre [px]. Returns their centres.
inline std::vector<cv::Point2d> draw_flare_chain(cv::Mat& img, double alpha,
                                                 const std::vector<double>& along_px,
                                                 double radius_px, double peak_dn) {
  std::vector<cv::Point2d> centres;
  const cv::Point2d c(0.5 * (img.cols - 1), 0.5 * (img.rows - 1));
  for (double m : along_px) {
    const cv::Point2d p(c.x + m * std::cos(alpha), c.y - m * std::sin(alpha));
    draw_flare(img, p, radius_px, peak_dn);
    centres.push_back(p);
  }
  return centres;
}

// Renders an aircraft silhouette (wing span and fuselage along `heading` rad) of the given
// span [px] at `centre`, blending the image toward `level_dn` by its coverage.
inline void draw_aircraft(cv::Mat& img, cv::Point2d centre, double span_px, double level_dn,
                          double heading = 0.3) {
  constexpr int kSup = 8;
  const double psf_px = 0.6;
  const int half = static_cast<int>(std::ceil(span_px * 0.6 + 3 * psf_px)) + 2;
  const cv::Rect box(static_cast<int>(std::floor(centre.x)) - half,
                     static_cast<int>(std::floor(centre.y)) - half, 2 * half + 1, 2 * half + 1);
  cv::Mat hi = cv::Mat::zeros(box.height * kSup, box.width * kSup, CV_32F);
  const cv::Point2d o((centre.x - box.x + 0.5) * kSup, (centre.y - box.y + 0.5) * kSup);
  const cv::Point2d u(std::cos(heading), std::sin(heading));  // along the wing
  const cv::Point2d v(-u.y, u.x);                              // along the fuselage
  const double s = span_px * kSup;
  auto quad = [&](cv::Point2d a, double len_a, cv::Point2d b, double len_b) {
    std::vector<cv::Point> pts;
    for (auto [i, j] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const cv::Point2d p = o + a * (0.5 * len_a * i) + b * (0.5 * len_b * j);
      pts.emplace_back(static_cast<int>(std::lround(p.x * 16)),
                       static_cast<int>(std::lround(p.y * 16)));
    }
    cv::fillConvexPoly(hi, pts, cv::Scalar(1.0), cv::LINE_AA, 4);
  };
  quad(u, s, v, std::max(0.12 * s, 1.0));         // wing
  quad(v, 0.8 * s, u, std::max(0.12 * s, 1.0));   // fuselage
  cv::GaussianBlur(hi, hi, cv::Size(0, 0), psf_px * kSup);
  cv::Mat cov;
  cv::resize(hi, cov, box.size(), 0, 0, cv::INTER_AREA);
  for (int y = 0; y < box.height; ++y) {
    const int iy = box.y + y;
    if (iy < 0 || iy >= img.rows) continue;
    for (int x = 0; x < box.width; ++x) {
      const int ix = box.x + x;
      if (ix < 0 || ix >= img.cols) continue;
      const float a = std::min(1.0f, cov.at<float>(y, x));
      float& p = img.at<float>(iy, ix);
      p = static_cast<float>(p + a * (level_dn - p));
    }
  }
}

// Adds Gaussian sensor noise and quantises to 8 bits.
inline cv::Mat finish_frame(const cv::Mat& img32, double noise_sigma_dn, unsigned seed) {
  cv::RNG rng(seed * 7919u + 13u);
  cv::Mat noise(img32.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma_dn);
  cv::Mat out;
  cv::Mat(img32 + noise).convertTo(out, CV_8U);
  return out;
}

// Intruder appearance against range for a 10 m wingspan at `ifov_rad` per pixel: span [px]
// and contrast [DN] after atmospheric extinction (Koschmieder, visibility `visibility_m`).
inline double span_px_at(double range_m, double ifov_rad = 0.48e-3, double span_m = 10.0) {
  return span_m / (range_m * ifov_rad);
}
inline double contrast_at(double range_m, double c0_dn, double visibility_m = 20000.0) {
  return c0_dn * std::exp(-3.912 * range_m / visibility_m);
}

}  // namespace aotrack::test
