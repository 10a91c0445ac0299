#pragma once
// Box plots for the lens flare evaluation (Fig. 8-11 style), drawn with OpenCV: per x value a box
// from q25 to q75 with the median, a whisker to q95, and optionally a second series' median as
// a line (the error before refinement). Errors above y_max are clipped to the top and marked
// with an arrow, as the paper groups its > 20 deg outliers. Pure function.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/flare_evaluation.h"

namespace aotrack::eval {

struct BoxPlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label = "angular error [deg]";
  std::vector<std::string> x_ticks;
  std::vector<ErrorStats> boxes;  // one per tick
  std::vector<double> line;       // optional: one value per tick (e.g. initial median)
  std::string box_name = "after refinement";
  std::string line_name = "prediction only (median)";
  double y_max = 10.0;
  std::optional<double> target;  // a dashed horizontal reference, e.g. 1 deg
  std::string target_name;
};

cv::Mat box_plot(const BoxPlotSpec& spec);

}  // namespace aotrack::eval
