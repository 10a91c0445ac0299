# app: the thin `aotrack` executable and its subcommands.
add_library(aotrack_app_commands
  sun_report.cpp
  sun_command.cpp
  demo_command.cpp
  flare_json.cpp
  frame_meta_options.cpp
  flare_command.cpp
  eval_flare_command.cpp
  eval_detections_command.cpp
  eval_boxes_command.cpp
  sim_command.cpp
  import_command.cpp
  info_command.cpp
  horizon_command.cpp
  skymask_command.cpp
  eval_command.cpp
  detect_command.cpp
  config_command.cpp
)
target_link_libraries(aotrack_app_commands
  PUBLIC aotrack_core aotrack_config aotrack_sequence aotrack_flare aotrack_sim aotrack_capture aotrack_terrain aotrack_eval aotrack_detectors CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE aotrack_warnings)

# The daemon's service plumbing: metrics text, HTTP status, systemd notify.
add_library(aotrack_app_service
  metrics_text.cpp
  status_server.cpp
  systemd_notifier.cpp
)
target_link_libraries(aotrack_app_service
  PUBLIC aotrack_core aotrack_runtime nlohmann_json::nlohmann_json PkgConfig::HTTPLIB PkgConfig::SYSTEMD
  PRIVATE aotrack_warnings)

# The daemon: `aotrack run`.
add_library(aotrack_app_daemon
  run_command.cpp
  daemon.cpp
  replay_feed.cpp
  live_feed.cpp
  live_source.cpp
  preview_writer.cpp
  track_outputs.cpp
)
target_link_libraries(aotrack_app_daemon
  PUBLIC aotrack_app_service aotrack_pipeline aotrack_sequence aotrack_capture aotrack_config aotrack_tracking
         aotrack_flare aotrack_terrain CLI11::CLI11 spdlog::spdlog opencv_imgcodecs opencv_imgproc
  PRIVATE aotrack_warnings)

add_executable(aotrack main.cpp)
target_link_libraries(aotrack PRIVATE aotrack_app_commands aotrack_app_daemon aotrack_warnings)
