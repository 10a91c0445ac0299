# fuzz: libFuzzer targets for the untrusted-input readers (CSV, YAML, ULog, live meta, frame
# files). Built only with -DAOTRACK_FUZZ=ON in a clang build tree (`make fuzz`); every library is
# then compiled with -fsanitize=fuzzer-no-link,address,undefined (set at the top level) and each
# target links libFuzzer's main. Seed corpora: fuzz/corpus/<target>/ (a few KB).
function(aotrack_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS} aotrack_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

aotrack_add_fuzzer(fuzz_csv SOURCES fuzz_csv.cpp LIBS aotrack_capture)
aotrack_add_fuzzer(fuzz_yaml SOURCES fuzz_yaml.cpp LIBS aotrack_config aotrack_sequence)
aotrack_add_fuzzer(fuzz_ulog SOURCES fuzz_ulog.cpp LIBS aotrack_capture)
aotrack_add_fuzzer(fuzz_meta SOURCES fuzz_meta.cpp LIBS aotrack_capture)
aotrack_add_fuzzer(fuzz_frame SOURCES fuzz_frame.cpp LIBS aotrack_sequence)
