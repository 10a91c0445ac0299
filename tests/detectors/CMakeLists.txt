aotrack_add_test(detectors_strip_morphology_test SOURCES strip_morphology_test.cpp
                 LIBS aotrack_detectors)
aotrack_add_test(detectors_morphological_detector_test SOURCES morphological_detector_test.cpp
                 LIBS aotrack_detectors)
aotrack_add_test(detectors_block_warp_test SOURCES block_warp_test.cpp LIBS aotrack_detectors)
aotrack_add_test(detectors_differencing_detector_test SOURCES differencing_detector_test.cpp
                 LIBS aotrack_detectors)
aotrack_add_test(detectors_pool_any_test SOURCES pool_any_test.cpp LIBS aotrack_detectors)
aotrack_add_test(detectors_frame_registration_test SOURCES frame_registration_test.cpp
                 LIBS aotrack_detectors)
aotrack_add_test(detectors_horizon_estimate_test SOURCES horizon_estimate_test.cpp LIBS aotrack_detectors)
aotrack_add_test(detectors_ground_tether_test SOURCES ground_tether_test.cpp LIBS aotrack_detectors)
aotrack_add_test(detectors_target_extent_test SOURCES target_extent_test.cpp LIBS aotrack_detectors)
