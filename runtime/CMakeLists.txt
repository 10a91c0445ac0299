# runtime: the real-time runtime: the staged frame pipeline (TBB flow graph), its bounded
# lock-free input queue, deadlines and degradation, the replay pacer, latency histograms and the
# runtime's configuration; the one place stage time is measured. Knows nothing of the algorithms.
add_library(aotrack_runtime
  pacer.cpp
  thread_priority.cpp
  stop_signal.cpp
  latency_histogram.cpp
  pipeline_config.cpp
)
target_link_libraries(aotrack_runtime PUBLIC aotrack_core TBB::tbb PRIVATE aotrack_warnings)
