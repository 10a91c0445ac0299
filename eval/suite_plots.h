#pragma once
// Bar charts for the Table I suite, drawn with OpenCV (PNG): one group of bars per scenario,
// one bar per series, an optional marker per scenario (the paper's figure). Pure function.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace aotrack::eval {

struct BarSeries {
  std::string name;
  std::vector<std::optional<double>> values;  // one per label; nullopt: no bar ("n/a")
  cv::Scalar colour;                          // BGR
};

// labels: one per group. markers: optional reference value per label (drawn as a black tick).
cv::Mat bar_chart(const std::string& title, const std::string& y_label,
                  const std::vector<std::string>& labels, const std::vector<BarSeries>& series,
                  const std::vector<std::optional<double>>& markers = {},
                  const std::string& marker_name = {});

}  // namespace aotrack::eval
