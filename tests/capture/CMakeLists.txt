aotrack_add_test(capture_g1000_import_test SOURCES g1000_import_test.cpp LIBS aotrack_capture)
aotrack_add_test(capture_ulog_test SOURCES ulog_test.cpp LIBS aotrack_capture)
aotrack_add_test(capture_nmea_test SOURCES nmea_test.cpp LIBS aotrack_capture)
aotrack_add_test(capture_attitude_datagram_test SOURCES attitude_datagram_test.cpp LIBS aotrack_capture)
aotrack_add_test(capture_udp_meta_input_test SOURCES udp_meta_input_test.cpp LIBS aotrack_capture)
aotrack_add_test(capture_aravis_source_test SOURCES aravis_source_test.cpp
                 LIBS aotrack_capture PkgConfig::ARAVIS)
aotrack_add_test(capture_v4l2_source_test SOURCES v4l2_source_test.cpp fake_v4l2.cpp
                 LIBS aotrack_capture opencv_imgcodecs)
