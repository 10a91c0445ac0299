#pragma once
// 8-connected components of a sparse binary image, as runs: each row's set pixels are found
// eight bytes at a time and stored as runs, runs that touch across neighbouring rows are
// joined by union-find. On the lens flare window's thresholded strip (a few thousand set pixels
// out of ~0.5 M) this is several times cheaper than cv::connectedComponents, which writes a
// label for every pixel and must then be scanned again to measure the components.

#include <opencv2/core.hpp>
#include <vector>

namespace aotrack::flare {

struct PixelRun {
  int row = 0;
  int c0 = 0;     // first column
  int c1 = 0;     // one past the last column
  int label = 0;  // its component, in [0, RunComponents::count())
};

class RunComponents {
 public:
  // Labels the components of `bin` (CV_8UC1, non-zero = set). Components are numbered in the
  // raster order of their first pixels; runs() lists every run in raster order. Returns count().
  int label(const cv::Mat& bin);
  const std::vector<PixelRun>& runs() const { return runs_; }
  int count() const { return count_; }

 private:
  int find(int a);
  std::vector<PixelRun> runs_;
  std::vector<int> parent_;  // provisional label -> parent (union-find)
  std::vector<int> final_;   // root provisional label -> component number
  int count_ = 0;
};

}  // namespace aotrack::flare
