# eval: scoring tracks against truth (Table I figures, AOT metrics, CLEAR-MOT), the Table I suite and the flare and detection evaluations, on top of pipeline/ and sim/.
add_library(aotrack_eval
  sequence_truth.cpp
  track_evaluation.cpp
  eval_report.cpp
  suite_plots.cpp
  suite.cpp
  flare_sequences.cpp
  flare_evaluation.cpp
  flare_plots.cpp
  detection_evaluation.cpp
  box_evaluation.cpp
)
target_link_libraries(aotrack_eval
  PUBLIC aotrack_core aotrack_config aotrack_sequence aotrack_pipeline aotrack_tracking nlohmann_json::nlohmann_json opencv_core
  PRIVATE aotrack_capture aotrack_detectors aotrack_flare aotrack_terrain aotrack_sim
          opencv_imgproc opencv_imgcodecs aotrack_warnings)
