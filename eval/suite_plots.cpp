#include "eval/suite_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace aotrack::eval {
namespace {

double nice_step(double range) {
  const double raw = range / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          const cv::Scalar& c = {0, 0, 0}) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat bar_chart(const std::string& title, const std::string& y_label,
                  const std::vector<std::string>& labels, const std::vector<BarSeries>& series,
                  const std::vector<std::optional<double>>& markers,
                  const std::string& marker_name) {
  const int group_w = std::max(40, 18 * static_cast<int>(series.size()) + 14);
  const int left = 70, right = 20, top = 50, bottom = 60;
  const int plot_h = 300;
  const int width = left + right + group_w * std::max<int>(1, static_cast<int>(labels.size()));
  cv::Mat img(top + plot_h + bottom, std::max(width, 420), CV_8UC3, cv::Scalar(255, 255, 255));
  double vmax = 0.0;
  for (const auto& s : series) {
    for (const auto& v : s.values) {
      if (v) vmax = std::max(vmax, *v);
    }
  }
  for (const auto& m : markers) {
    if (m) vmax = std::max(vmax, *m);
  }
  if (!(vmax > 0)) vmax = 1.0;
  const double step = nice_step(vmax);
  const double ymax = std::ceil(vmax / step) * step;
  auto y_of = [&](double v) {
    return top + plot_h - static_cast<int>(std::lround(v / ymax * plot_h));
  };
  text(img, title, {left, 25}, 0.6);
  text(img, y_label, {5, top - 10});
  for (double v = 0; v <= ymax + 1e-9; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {img.cols - right, y}, {225, 225, 225}, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    text(img, buf, {5, y + 4}, 0.4);
  }
  cv::line(img, {left, top + plot_h}, {img.cols - right, top + plot_h}, {0, 0, 0}, 1);
  for (std::size_t g = 0; g < labels.size(); ++g) {
    const int x0 = left + static_cast<int>(g) * group_w + 7;
    for (std::size_t s = 0; s < series.size(); ++s) {
      const int x = x0 + static_cast<int>(s) * 18;
      const auto& v = g < series[s].values.size() ? series[s].values[g] : std::nullopt;
      if (v) {
        cv::rectangle(img, {x, y_of(*v)}, {x + 15, top + plot_h}, series[s].colour, cv::FILLED);
      } else {
        text(img, "-", {x + 4, top + plot_h - 4}, 0.4, {120, 120, 120});
      }
    }
    if (g < markers.size() && markers[g]) {
      const int y = y_of(*markers[g]);
      cv::line(img, {x0 - 3, y}, {x0 + 18 * static_cast<int>(series.size()), y}, {0, 0, 0}, 2);
    }
    text(img, labels[g], {x0, top + plot_h + 18}, 0.45);
  }
  // Legend.
  int lx = left;
  const int ly = top + plot_h + 42;
  for (const auto& s : series) {
    cv::rectangle(img, {lx, ly - 10}, {lx + 12, ly + 2}, s.colour, cv::FILLED);
    text(img, s.name, {lx + 16, ly});
    lx += 30 + 8 * static_cast<int>(s.name.size());
  }
  if (!marker_name.empty()) {
    cv::line(img, {lx, ly - 4}, {lx + 14, ly - 4}, {0, 0, 0}, 2);
    text(img, marker_name, {lx + 18, ly});
  }
  return img;
}

}  // namespace aotrack::eval
