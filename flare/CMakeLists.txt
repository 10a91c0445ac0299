# flare: sun position, flare direction (sun or image), window, candidates, refinement, verification.
add_library(aotrack_flare
  spa_tables.cpp
  sun_position.cpp
  sun_in_camera.cpp
  sun_for_frame.cpp
  flare_config.cpp
  flare_result.cpp
  flare_window.cpp
  run_components.cpp
  flare_candidates.cpp
  ghost_rim.cpp
  line_fit.cpp
  image_direction.cpp
  flare_verifier.cpp
  flare_detector.cpp
  flare_overlay.cpp
)
target_link_libraries(aotrack_flare PUBLIC aotrack_core opencv_core opencv_imgproc
                      PRIVATE aotrack_warnings)
