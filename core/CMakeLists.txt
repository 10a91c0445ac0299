# core: time, geodesy, rotations, camera model and the shared types every module builds on.
add_library(aotrack_core
  time.cpp
  geodesy.cpp
  rotation.cpp
  camera.cpp
)
target_include_directories(aotrack_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aotrack_core PUBLIC Eigen3::Eigen PRIVATE aotrack_warnings)
