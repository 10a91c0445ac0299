#include "eval/flare_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace aotrack::eval {
namespace {

void put(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.42,
         const cv::Scalar& c = {0, 0, 0}) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat box_plot(const BoxPlotSpec& spec) {
  const int n = static_cast<int>(spec.x_ticks.size());
  const int left = 60, right = 20, top = 60, bottom = 60, plot_h = 300;
  const int slot = std::max(34, 520 / std::max(1, n));
  const int width = std::max(520, left + right + slot * std::max(1, n));
  cv::Mat img(top + plot_h + bottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const double ymax = spec.y_max;
  const auto y_of = [&](double v) {
    return top + plot_h - static_cast<int>(std::lround(std::min(v, ymax) / ymax * plot_h));
  };
  const auto x_of = [&](int i) { return left + slot * i + slot / 2; };
  put(img, spec.title, {left, 18}, 0.55);
  // Legend.
  cv::rectangle(img, {left, 26}, {left + 14, 38}, {200, 120, 40}, cv::FILLED);
  put(img, spec.box_name + " (q25-q75, median, q95)", {left + 20, 37});
  if (!spec.line.empty()) {
    cv::line(img, {left + 310, 32}, {left + 330, 32}, {40, 40, 220}, 2, cv::LINE_AA);
    put(img, spec.line_name, {left + 336, 37});
  }
  // Grid.
  const double step = ymax <= 5 ? 1.0 : ymax <= 12 ? 2.0 : ymax <= 30 ? 5.0 : 10.0;
  for (double v = 0; v <= ymax + 1e-9; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {width - right, y}, {230, 230, 230}, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    put(img, buf, {8, y + 4}, 0.4);
  }
  put(img, spec.y_label, {8, top - 8}, 0.4);
  cv::line(img, {left, top + plot_h}, {width - right, top + plot_h}, {0, 0, 0}, 1);
  cv::line(img, {left, top}, {left, top + plot_h}, {0, 0, 0}, 1);
  if (spec.target) {
    const int y = y_of(*spec.target);
    for (int x = left; x < width - right; x += 12) {
      cv::line(img, {x, y}, {std::min(x + 6, width - right), y}, {0, 150, 0}, 1);
    }
    put(img, spec.target_name, {width - right - 140, y - 4}, 0.38, {0, 120, 0});
  }
  const int half = std::max(6, slot / 3);
  for (int i = 0; i < n; ++i) {
    const int x = x_of(i);
    put(img, spec.x_ticks[static_cast<std::size_t>(i)], {x - 12, top + plot_h + 18}, 0.38);
    if (i >= static_cast<int>(spec.boxes.size())) continue;
    const ErrorStats& b = spec.boxes[static_cast<std::size_t>(i)];
    if (b.n == 0) continue;
    cv::line(img, {x, y_of(b.q75)}, {x, y_of(b.q95)}, {120, 70, 20}, 1, cv::LINE_AA);
    cv::rectangle(img, {x - half, y_of(b.q75)}, {x + half, y_of(b.q25)}, {200, 120, 40},
                  cv::FILLED);
    cv::line(img, {x - half, y_of(b.median)}, {x + half, y_of(b.median)}, {0, 0, 0}, 2);
    cv::line(img, {x - half / 2, y_of(b.q95)}, {x + half / 2, y_of(b.q95)}, {120, 70, 20}, 1);
    if (b.q95 > ymax) {
      cv::arrowedLine(img, {x, top + 14}, {x, top}, {0, 0, 200}, 1, cv::LINE_AA, 0, 0.4);
    }
  }
  if (!spec.line.empty()) {
    for (int i = 0; i + 1 < n && i + 1 < static_cast<int>(spec.line.size()); ++i) {
      cv::line(img, {x_of(i), y_of(spec.line[static_cast<std::size_t>(i)])},
               {x_of(i + 1), y_of(spec.line[static_cast<std::size_t>(i + 1)])}, {40, 40, 220}, 2,
               cv::LINE_AA);
    }
  }
  put(img, spec.x_label, {left + (width - left - right) / 2 - 60, top + plot_h + 44}, 0.45);
  return img;
}

}  // namespace aotrack::eval
