aotrack_add_test(core_time_test SOURCES time_test.cpp LIBS aotrack_core)
aotrack_add_test(core_geodesy_test SOURCES geodesy_test.cpp LIBS aotrack_core)
aotrack_add_test(core_rotation_test SOURCES rotation_test.cpp LIBS aotrack_core)
aotrack_add_test(core_camera_test SOURCES camera_test.cpp LIBS aotrack_core)
