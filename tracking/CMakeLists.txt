# tracking: detection fusion, multi-target tracker in stabilised bearing space, false-track filters.
add_library(aotrack_tracking
  bearing.cpp
  bearing_filter.cpp
  hungarian.cpp
  association.cpp
  tracking_config.cpp
  measurement_noise.cpp
  body_rotation.cpp
  attitude_aiding.cpp
  image_attitude.cpp
  fusion.cpp
  track.cpp
  filter_geometry.cpp
  static_filter.cpp
  flare_filter.cpp
  ground_filter.cpp
  range_estimate.cpp
  tracker.cpp
  track_json.cpp
)
target_link_libraries(aotrack_tracking
  PUBLIC aotrack_core nlohmann_json::nlohmann_json
  PRIVATE aotrack_warnings)
