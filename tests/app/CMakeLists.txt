aotrack_add_test(app_sun_cli_test SOURCES sun_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(app_sun_cli_test aotrack)
