# detectors: the morphological (close-minus-open) sky detector and the ego-motion-compensated differencing detector.
add_library(aotrack_detectors
  detector_params.cpp
  strip_morphology.cpp
  tile_noise.cpp
  blob_extractor.cpp
  detection_util.cpp
  target_extent.cpp
  morphological_detector.cpp
  infinite_homography.cpp
  block_warp.cpp
  pool_any.cpp
  frame_registration.cpp
  differencing_detector.cpp
  horizon_estimate.cpp
  ground_tether.cpp
)
target_link_libraries(aotrack_detectors
  PUBLIC aotrack_core opencv_core opencv_imgproc TBB::tbb
  PRIVATE aotrack_warnings)
