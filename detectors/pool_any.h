#pragma once
// Flare and sky masks at the registration's pyramid levels.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace aotrack::detectors {

// A mask at a pyramid level: a level pixel is 255 when any full-resolution pixel of its
// 2^level x 2^level block is non-zero (conservative for flare masks). `row` is scratch.
void pool_any(const cv::Mat& mask, int level, cv::Size size, cv::Mat& out,
              std::vector<std::uint8_t>& row);

}  // namespace aotrack::detectors
