#include "flare/run_components.h"

#include <cstdint>
#include <cstring>

namespace aotrack::flare {

int RunComponents::find(int a) {
  while (parent_[static_cast<std::size_t>(a)] != a) {
    auto& p = parent_[static_cast<std::size_t>(a)];
    p = parent_[static_cast<std::size_t>(p)];  // path halving
    a = p;
  }
  return a;
}

int RunComponents::label(const cv::Mat& bin) {
  CV_Assert(bin.type() == CV_8UC1);
  runs_.clear();
  parent_.clear();
  const int cols = bin.cols;
  std::size_t prev_begin = 0;
  std::size_t prev_end = 0;
  for (int r = 0; r < bin.rows; ++r) {
    const std::uint8_t* b = bin.ptr<std::uint8_t>(r);
    const std::size_t row_begin = runs_.size();
    int c = 0;
    while (c < cols) {
      for (std::uint64_t word = 0; c + 8 <= cols; c += 8) {
        std::memcpy(&word, b + c, sizeof(word));
        if (word != 0) break;
      }
      while (c < cols && b[c] == 0) ++c;
      if (c >= cols) break;
      const int c0 = c;
      while (c < cols && b[c] != 0) ++c;
      runs_.push_back({r, c0, c, -1});
    }
    const std::size_t row_end = runs_.size();
    // Runs of both rows are sorted by column. A run of the row above touches this one (8-
    // connectivity) when it starts at or before this one's end and ends at or after its start,
    // both with one pixel of diagonal reach: above.c0 <= c1 and above.c1 >= c0 (ends exclusive).
    std::size_t j = prev_begin;
    for (std::size_t i = row_begin; i < row_end; ++i) {
      PixelRun& run = runs_[i];
      while (j < prev_end && runs_[j].c1 < run.c0) ++j;
      for (std::size_t k = j; k < prev_end && runs_[k].c0 <= run.c1; ++k) {
        const int above = find(runs_[k].label);
        if (run.label < 0) {
          run.label = above;
        } else if (const int mine = find(run.label); mine != above) {
          // The smaller provisional label stays the root.
          parent_[static_cast<std::size_t>(std::max(mine, above))] = std::min(mine, above);
          run.label = std::min(mine, above);
        }
      }
      if (run.label < 0) {
        run.label = static_cast<int>(parent_.size());
        parent_.push_back(run.label);
      }
    }
    prev_begin = row_begin;
    prev_end = row_end;
  }
  final_.assign(parent_.size(), -1);
  count_ = 0;
  for (PixelRun& run : runs_) {
    int& id = final_[static_cast<std::size_t>(find(run.label))];
    if (id < 0) id = count_++;
    run.label = id;
  }
  return count_;
}

}  // namespace aotrack::flare
