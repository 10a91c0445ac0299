# sequence: the recording format: sequence types, sequence.yaml, the CSV tables (frame tables,
# nav, attitude, truth), the writer, frame images and video, checks and the replay schedule.
add_library(aotrack_sequence
  sequence.cpp
  sequence_csv.cpp
  sequence_csv_write.cpp
  sequence_writer.cpp
  frame_image.cpp
  image_header.cpp
  sequence_yaml.cpp
  sequence_loader.cpp
  frame_reader.cpp
  sequence_check.cpp
  replay_schedule.cpp
  truth_boxes.cpp
)
target_link_libraries(aotrack_sequence
  PUBLIC aotrack_core aotrack_config opencv_core
  PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio yaml-cpp aotrack_warnings)
