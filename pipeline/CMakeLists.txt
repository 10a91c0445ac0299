# pipeline: the composition root: the per-frame chain (decode -> flare -> morph | diff -> track),
# its options and statistics, the DTM terrain adapter, the horizon refresher and the shared meta
# feed; the daemon and the evaluations run this one chain.
add_library(aotrack_pipeline
  dtm_terrain_query.cpp
  horizon_refresher.cpp
  frame_chain.cpp
  sequential_runner.cpp
)
target_link_libraries(aotrack_pipeline
  PUBLIC aotrack_core aotrack_runtime aotrack_config aotrack_sequence aotrack_tracking aotrack_flare
         aotrack_terrain opencv_core TBB::tbb
  PRIVATE aotrack_capture aotrack_detectors opencv_imgproc spdlog::spdlog aotrack_warnings)
