# capture: live sources (V4L2, Aravis, UDP meta: NMEA and JSON attitude) and importers of real logs (G1000 CSV, PX4 ULog).
add_library(aotrack_capture
  ulog.cpp
  log_import.cpp
  g1000_import.cpp
  ulog_import.cpp
  video_import.cpp
  nmea.cpp
  attitude_datagram.cpp
  udp_meta_input.cpp
  v4l2_io.cpp
  v4l2_convert.cpp
  v4l2_source.cpp
  aravis_source.cpp
)
target_link_libraries(aotrack_capture
  PUBLIC aotrack_core aotrack_config aotrack_sequence opencv_core
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE opencv_videoio aotrack_warnings PkgConfig::ARAVIS)
target_link_libraries(aotrack_capture PRIVATE opencv_imgcodecs)  # V4L2 MJPG decode
