#include "detectors/horizon_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace aotrack::detectors {

HorizonEstimate estimate_sky_mask(const cv::Mat& image, cv::Mat& mask, int margin_px,
                                  double min_step_dn) {
  HorizonEstimate out;
  // Halvings down to 300-600 px width (OpenCV's area resize is several times faster for a
  // factor of 2 than for a large one): f is a power of two.
  int f = 1;
  cv::Mat small = image;
  while (small.cols / 2 >= 300 && small.rows / 2 >= 2) {
    cv::Mat half;
    cv::resize(small, half, cv::Size(small.cols / 2, small.rows / 2), 0, 0, cv::INTER_AREA);
    small = half;
    f *= 2;
  }
  cv::Mat s32;
  small.convertTo(s32, CV_32F);
  cv::GaussianBlur(s32, s32, cv::Size(3, 3), 0);
  cv::Mat lap;
  cv::Laplacian(s32, lap, CV_32F);
  lap = cv::abs(lap);
  cv::blur(lap, lap, cv::Size(5, 5));
  const cv::Mat F = s32 - 2.0 * lap;
  const int h = F.rows;
  const int w = F.cols;
  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> col_row(static_cast<std::size_t>(w), -1.0);
  std::vector<double> cum(static_cast<std::size_t>(h + 1));
  // Mean of F over rows [a, b) of the current column, from its prefix sums.
  const auto mean_rows = [&cum](int a, int b) {
    return (cum[static_cast<std::size_t>(b)] - cum[static_cast<std::size_t>(a)]) / (b - a);
  };
  for (int x = 0; x < w; ++x) {
    cum[0] = 0;
    for (int y = 0; y < h; ++y) {
      cum[static_cast<std::size_t>(y + 1)] = cum[static_cast<std::size_t>(y)] + F.at<float>(y, x);
    }
    double best = -1e9;
    int best_k = -1;
    for (int k = std::max(1, h / 20); k < h - h / 20; ++k) {
      const double step = mean_rows(0, k) - mean_rows(k, h);
      if (step > best) {
        best = step;
        best_k = k;
      }
    }
    // The split must be a step, not a trend: across a band of h/10 rows on either side of it
    // the change must still be min_step_dn (a smooth sky gradient gives the same global
    // difference at every split, and no local one).
    const int band = std::max(2, h / 10);
    const int lo = std::max(0, best_k - band), hi = std::min(h, best_k + band);
    const double local =
        best_k > lo && hi > best_k ? mean_rows(lo, best_k) - mean_rows(best_k, hi) : 0.0;
    if (best >= min_step_dn && local >= min_step_dn) {
      xs.push_back(x);
      ys.push_back(best_k);
      col_row[static_cast<std::size_t>(x)] = best_k;
    }
  }
  out.columns_used = static_cast<int>(xs.size());
  mask.create(image.size(), CV_8UC1);
  if (xs.size() < static_cast<std::size_t>(w) / 3) {
    mask.setTo(255);
    out.method = "none (no horizon found: all sky)";
    out.sky_fraction = 1.0;
    return out;
  }
  // The line most columns agree on: of the lines through pairs of split rows (of about 60
  // columns spread over the frame), the one with the most rows within `tol` small pixels, refitted
  // to those rows by least squares. Columns whose split went elsewhere (sea glint below the
  // horizon, the sun's halo, a cloud bank) are outliers of it, not a bend of it.
  const double tol = std::max(2.0, 0.01 * h);
  const auto inliers_of = [&](double la, double lb, std::vector<char>* use) {
    int n = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const bool in = std::abs(ys[i] - (la * xs[i] + lb)) <= tol;
      n += in;
      if (use) (*use)[i] = in;
    }
    return n;
  };
  double a = 0.0;
  double b = 0.0;
  int best_in = -1;
  const std::size_t step = std::max<std::size_t>(1, xs.size() / 60);  // <= ~60 sampled columns
  for (std::size_t i = 0; i < xs.size(); i += step) {
    for (std::size_t j = i + step; j < xs.size(); j += step) {
      const double la = (ys[j] - ys[i]) / (xs[j] - xs[i]);
      const double lb = ys[i] - la * xs[i];
      const int n = inliers_of(la, lb, nullptr);
      if (n > best_in) {
        best_in = n;
        a = la;
        b = lb;
      }
    }
  }
  std::vector<char> use(xs.size(), 1);
  inliers_of(a, b, &use);
  {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!use[i]) continue;
      n += 1;
      sx += xs[i];
      sy += ys[i];
      sxx += xs[i] * xs[i];
      sxy += xs[i] * ys[i];
    }
    const double det = n * sxx - sx * sx;
    if (n >= 3 && std::abs(det) > 1e-9) {
      a = (n * sxy - sx * sy) / det;
      b = (sy - a * sx) / n;
    }
  }
  const int agree = inliers_of(a, b, &use);
  out.line_fraction = static_cast<double>(agree) / static_cast<double>(xs.size());
  std::vector<double> row(static_cast<std::size_t>(w));
  const bool line = out.line_fraction >= 0.6;
  if (line) {
    for (int x = 0; x < w; ++x) row[static_cast<std::size_t>(x)] = a * x + b;
    out.method = "line";
  } else {
    // Per column, gaps filled from the line, then a median over 9 columns.
    std::vector<double> raw(static_cast<std::size_t>(w));
    for (int x = 0; x < w; ++x) {
      const double r = col_row[static_cast<std::size_t>(x)];
      raw[static_cast<std::size_t>(x)] = r >= 0 ? r : a * x + b;
      // A line that a good part of the columns agree with is a floor for the sky: a column
      // split below it went to sea glint or bright ground.
      if (out.line_fraction >= 0.3) {
        raw[static_cast<std::size_t>(x)] =
            std::min(raw[static_cast<std::size_t>(x)], a * x + b + tol);
      }
    }
    for (int x = 0; x < w; ++x) {
      std::vector<double> win;
      for (int k = std::max(0, x - 4); k <= std::min(w - 1, x + 4); ++k)
        win.push_back(raw[static_cast<std::size_t>(k)]);
      std::nth_element(win.begin(), win.begin() + static_cast<long>(win.size() / 2), win.end());
      row[static_cast<std::size_t>(x)] = win[win.size() / 2];
    }
    out.method = out.line_fraction >= 0.3 ? "columns above the line" : "columns";
  }
  out.slope = a;
  out.row_at_centre = (a * (w / 2.0) + b + 0.5) * f - 0.5;
  // The first non-sky row of each small column (the f full-resolution columns it covers share
  // it; the last one also covers the columns past w f), then the mask row by row, a run of f
  // bytes at a time.
  std::vector<int> first_ground(static_cast<std::size_t>(w));
  long sky = 0;
  for (int sx = 0; sx < w; ++sx) {
    const double hr = (row[static_cast<std::size_t>(sx)] + 0.5) * f - 0.5 - margin_px;
    const int g = static_cast<int>(std::clamp(std::ceil(hr), 0.0, static_cast<double>(image.rows)));
    first_ground[static_cast<std::size_t>(sx)] = g;
    const int x0 = sx * f;
    const int x1 = sx == w - 1 ? image.cols : x0 + f;
    sky += static_cast<long>(g) * (x1 - x0);
  }
  for (int y = 0; y < image.rows; ++y) {
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int sx = 0; sx < w; ++sx) {
      const int x0 = sx * f;
      const int x1 = sx == w - 1 ? image.cols : x0 + f;
      std::memset(m + x0, y < first_ground[static_cast<std::size_t>(sx)] ? 255 : 0,
                  static_cast<std::size_t>(x1 - x0));
    }
  }
  out.sky_fraction = static_cast<double>(sky) / static_cast<double>(image.total());
  return out;
}

}  // namespace aotrack::detectors
