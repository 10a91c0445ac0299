# flare: sun position (NREL SPA), flare direction from the sun, and (later) lens flare extraction.
add_library(aotrack_flare
  spa_tables.cpp
  sun_position.cpp
  sun_in_camera.cpp
)
target_link_libraries(aotrack_flare PUBLIC aotrack_core PRIVATE aotrack_warnings)
