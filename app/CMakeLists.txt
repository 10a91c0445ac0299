# app: the thin `aotrack` executable and its subcommands.
add_library(aotrack_app_commands
  sun_report.cpp
  sun_command.cpp
  demo_command.cpp
)
target_link_libraries(aotrack_app_commands
  PUBLIC aotrack_core aotrack_flare CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE aotrack_warnings)

add_executable(aotrack main.cpp)
target_link_libraries(aotrack PRIVATE aotrack_app_commands aotrack_warnings)
