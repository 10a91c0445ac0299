# capture: frame and meta sources: recorded sequences and imported logs (G1000 CSV, PX4 ULog) now; replay, V4L2, Aravis later.
add_library(aotrack_capture
  ulog.cpp
  log_import.cpp
  g1000_import.cpp
  ulog_import.cpp
  frame_reader.cpp
  sequence_check.cpp
  nmea.cpp
  attitude_datagram.cpp
  udp_meta_input.cpp
  replay_schedule.cpp
  v4l2_io.cpp
  v4l2_convert.cpp
  v4l2_source.cpp
  aravis_source.cpp
)
target_link_libraries(aotrack_capture
  PUBLIC aotrack_core aotrack_config opencv_core
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE opencv_videoio aotrack_warnings PkgConfig::ARAVIS)
target_link_libraries(aotrack_capture PRIVATE opencv_imgcodecs)  # V4L2 MJPG decode
