# tests: GoogleTest suites, one file per unit under tests/<module>/, whole-pipeline tests in
# tests/integration/. Each test file is its own executable so failures are easy to rerun.

# Tests marked TSAN also run under ThreadSanitizer (`make tsan` builds aotrack_tsan_tests and
# runs the tests labelled tsan).
add_custom_target(aotrack_tsan_tests)

# aotrack_add_test(<name> [TSAN] SOURCES ... LIBS ...)
function(aotrack_add_test name)
  cmake_parse_arguments(T "TSAN" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main aotrack_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AOTRACK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    AOTRACK_BINARY="$<TARGET_FILE:aotrack>")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(T_TSAN)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS tsan)
    add_dependencies(aotrack_tsan_tests ${name})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

# One CMakeLists.txt per module folder lists its tests.
foreach(module architecture core runtime sequence config flare terrain detectors tracking capture sim pipeline eval app integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
