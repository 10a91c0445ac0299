aotrack_add_test(integration_replay_pipeline_test SOURCES replay_pipeline_test.cpp
                 LIBS nlohmann_json::nlohmann_json)
add_dependencies(integration_replay_pipeline_test aotrack)
aotrack_add_test(integration_live_camera_test SOURCES live_camera_test.cpp
                 LIBS nlohmann_json::nlohmann_json)
add_dependencies(integration_live_camera_test aotrack)
aotrack_add_test(integration_detection_rate_test SOURCES detection_rate_test.cpp
                 LIBS nlohmann_json::nlohmann_json)
add_dependencies(integration_detection_rate_test aotrack)
find_package(GDAL REQUIRED)
find_package(ZLIB REQUIRED)
aotrack_add_test(integration_faults_test SOURCES faults_test.cpp
                 LIBS nlohmann_json::nlohmann_json opencv_imgcodecs GDAL::GDAL ZLIB::ZLIB)
add_dependencies(integration_faults_test aotrack)
# The live page in headless Chromium (scripts/install-deps installs it).
aotrack_add_test(integration_live_page_test SOURCES live_page_test.cpp
                 LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(integration_live_page_test PRIVATE AOTRACK_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(integration_live_page_test aotrack)
