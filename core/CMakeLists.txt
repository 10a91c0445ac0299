# core: time, geodesy, rotations, camera model and the shared types every module builds on.
add_library(aotrack_core
  time.cpp
  geodesy.cpp
  rotation.cpp
  camera.cpp
  diagnostic.cpp
  csv.cpp
  sequence.cpp
  sequence_csv.cpp
  sequence_writer.cpp
  frame_image.cpp
  meta_feed.cpp
  clock.cpp
)
target_include_directories(aotrack_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aotrack_core PUBLIC Eigen3::Eigen TBB::tbb PRIVATE aotrack_warnings)
# Sequence format I/O: cv::Mat in the frame API (core), PNG/PGM/TIFF files of the frames
# (imgcodecs) and their mono conversion (imgproc). Video decoding (videoio) stays in capture/.
target_link_libraries(aotrack_core PUBLIC opencv_core PRIVATE opencv_imgcodecs opencv_imgproc)
