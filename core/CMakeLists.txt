# core: time, angles, rotations, geodesy, camera model and spec, results, CSV, detection and meta types, meta feed, clock: the foundation every module builds on.
add_library(aotrack_core
  time.cpp
  geodesy.cpp
  rotation.cpp
  camera.cpp
  diagnostic.cpp
  csv.cpp
  camera_spec.cpp
  flare_observation.cpp
  meta_feed.cpp
  clock.cpp
)
target_include_directories(aotrack_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aotrack_core PUBLIC Eigen3::Eigen TBB::tbb PRIVATE aotrack_warnings)
target_link_libraries(aotrack_core PUBLIC opencv_core)
