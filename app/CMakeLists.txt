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
  contact_sheet_command.cpp
)
target_link_libraries(aotrack_app_commands
  PUBLIC aotrack_core aotrack_config aotrack_sequence aotrack_flare aotrack_sim aotrack_capture aotrack_terrain aotrack_eval aotrack_detectors CLI11::CLI11 nlohmann_json::nlohmann_json
         opencv_imgcodecs opencv_imgproc opencv_videoio
  PRIVATE aotrack_warnings)

# The live page (app/web/), compiled into the binary as string literals.
set(AOTRACK_WEB_FILES index.html live.js live.css)
set(AOTRACK_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
list(TRANSFORM AOTRACK_WEB_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/ OUTPUT_VARIABLE AOTRACK_WEB_PATHS)
list(JOIN AOTRACK_WEB_FILES "," AOTRACK_WEB_LIST)
add_custom_command(
  OUTPUT ${AOTRACK_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${AOTRACK_WEB_CPP} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web
          -DFILES=${AOTRACK_WEB_LIST} -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_assets.cmake
  VERBATIM
  DEPENDS ${AOTRACK_WEB_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_assets.cmake
  COMMENT "Embedding the live page (app/web)")

# The daemon's service plumbing: metrics text, HTTP status and the live page, systemd notify.
add_library(aotrack_app_service
  metrics_text.cpp
  status_server.cpp
  systemd_notifier.cpp
  ${AOTRACK_WEB_CPP}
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
  preview_drawing.cpp
  preview_writer.cpp
  live_view.cpp
  track_outputs.cpp
)
target_link_libraries(aotrack_app_daemon
  PUBLIC aotrack_app_service aotrack_pipeline aotrack_sequence aotrack_capture aotrack_config aotrack_tracking
         aotrack_flare aotrack_terrain CLI11::CLI11 spdlog::spdlog opencv_imgcodecs opencv_imgproc
  PRIVATE aotrack_warnings)

add_executable(aotrack main.cpp)
target_link_libraries(aotrack PRIVATE aotrack_app_commands aotrack_app_daemon aotrack_warnings)
