# sim: scenario model, trajectories, renderer and sequence writing for synthetic flights (`aotrack sim`).
add_library(aotrack_sim
  scenario.cpp
  scenario_yaml.cpp
  ownship_trajectory.cpp
  intruder_track.cpp
  render_terrain.cpp
  aircraft_shape.cpp
  flare_layout.cpp
  prepared_camera.cpp
  renderer.cpp
  simulation.cpp
)
target_link_libraries(aotrack_sim
  PUBLIC aotrack_core aotrack_config aotrack_sequence aotrack_flare aotrack_terrain opencv_core TBB::tbb
  PRIVATE aotrack_warnings)
