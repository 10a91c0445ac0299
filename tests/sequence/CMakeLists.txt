aotrack_add_test(sequence_sequence_test SOURCES sequence_test.cpp LIBS aotrack_sequence)
aotrack_add_test(sequence_sequence_csv_test SOURCES sequence_csv_test.cpp LIBS aotrack_sequence)
aotrack_add_test(sequence_frame_image_test SOURCES frame_image_test.cpp LIBS aotrack_sequence opencv_imgcodecs)
aotrack_add_test(sequence_image_header_test SOURCES image_header_test.cpp LIBS aotrack_sequence opencv_imgcodecs)
aotrack_add_test(sequence_sequence_yaml_test SOURCES sequence_yaml_test.cpp LIBS aotrack_sequence)
aotrack_add_test(sequence_replay_schedule_test SOURCES replay_schedule_test.cpp LIBS aotrack_sequence)
aotrack_add_test(sequence_sequence_roundtrip_test SOURCES sequence_roundtrip_test.cpp
                 LIBS aotrack_sequence opencv_videoio)
