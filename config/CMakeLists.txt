# config: typed configuration from YAML (daemon, camera files, every algorithm's parameters), validated with errors naming file, line and key.
add_library(aotrack_config
  yaml_reader.cpp
  camera_yaml.cpp
  daemon_config.cpp
  algorithm_config.cpp
  net_address.cpp
)
target_link_libraries(aotrack_config
  PUBLIC aotrack_core aotrack_runtime aotrack_flare aotrack_detectors aotrack_tracking yaml-cpp
  PRIVATE aotrack_warnings)
