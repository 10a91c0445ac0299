find_package(GDAL REQUIRED)
aotrack_add_test(terrain_dtm_test SOURCES dtm_test.cpp LIBS aotrack_terrain GDAL::GDAL)
aotrack_add_test(terrain_horizon_test SOURCES horizon_test.cpp LIBS aotrack_terrain GDAL::GDAL)
aotrack_add_test(terrain_ray_terrain_test SOURCES ray_terrain_test.cpp LIBS aotrack_terrain GDAL::GDAL)
aotrack_add_test(terrain_sky_mask_test SOURCES sky_mask_test.cpp LIBS aotrack_terrain)
aotrack_add_test(terrain_cli_test SOURCES terrain_cli_test.cpp
                 LIBS aotrack_core GDAL::GDAL nlohmann_json::nlohmann_json aotrack_sequence)
add_dependencies(terrain_cli_test aotrack)
