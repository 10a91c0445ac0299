#pragma once
// Scratch images that keep their memory between frames: a view of the requested size into a
// backing image that only grows. The lens flare window changes size with alpha every pass; a
// fresh cv::Mat each time would map and fault in new pages every frame.
//
// OpenCV filters read beyond a view's edges into its parent unless told BORDER_ISOLATED: pass it
// to every filter on these views.

#include <opencv2/core.hpp>

namespace aotrack::flare {

class ScratchBuffer {
 public:
  // A rows x cols view of the given type; its content is unspecified.
  cv::Mat& view(int rows, int cols, int type) {
    if (backing_.type() != type || backing_.rows < rows || backing_.cols < cols) {
      backing_.create(std::max(rows, backing_.type() == type ? backing_.rows : 0),
                      std::max(cols, backing_.type() == type ? backing_.cols : 0), type);
    }
    view_ = backing_(cv::Rect(0, 0, cols, rows));
    return view_;
  }
  cv::Mat& view() { return view_; }
  const cv::Mat& view() const { return view_; }

 private:
  cv::Mat backing_;
  cv::Mat view_;
};

}  // namespace aotrack::flare
