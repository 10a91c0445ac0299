#pragma once
// Labelled boxes of real footage (truth/boxes.csv): per frame and object, the box in pixels.
//   frame_index,object_id,class,x,y,width,height
// x, y: the box's top-left corner; width, height > 0 [px]. One row per object per frame.
// read_box_labels() also reads the labels of the Svanström drone detection dataset
// (frame,label,x,y,width,height; one object per frame), giving object_id 1.
// Errors name the file, line and column.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/status.h"

namespace aotrack::sequence {

struct TruthBox {
  std::int64_t frame_index = 0;
  int object_id = 1;
  std::string object_class;                            // e.g. AIRPLANE, HELICOPTER, DRONE, BIRD
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;  // [px]
};

// truth/boxes.csv, or a Svanström-style label file (told apart by the header).
core::Result<std::vector<TruthBox>> read_box_labels(const std::filesystem::path& file);
core::Status write_truth_boxes(const std::filesystem::path& file,
                               const std::vector<TruthBox>& boxes);

}  // namespace aotrack::sequence
