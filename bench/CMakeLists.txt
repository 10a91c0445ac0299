# bench: Google Benchmark programs; run them from build/bin and report medians (docs/results.md).
function(aotrack_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main
                                        aotrack_warnings)
endfunction()

aotrack_add_bench(bench_sun_position SOURCES sun_position_bench.cpp LIBS aotrack_flare)
aotrack_add_bench(bench_flare SOURCES flare_bench.cpp LIBS aotrack_flare opencv_imgcodecs)
target_compile_definitions(bench_flare PRIVATE
  AOTRACK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
aotrack_add_bench(bench_terrain SOURCES terrain_bench.cpp LIBS aotrack_terrain)
target_compile_definitions(bench_terrain PRIVATE
  AOTRACK_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
aotrack_add_bench(bench_detectors SOURCES detectors_bench.cpp LIBS aotrack_detectors)
target_include_directories(bench_detectors PRIVATE ${PROJECT_SOURCE_DIR})
aotrack_add_bench(bench_sim_render SOURCES sim_render_bench.cpp LIBS aotrack_sim aotrack_terrain)
target_compile_definitions(bench_sim_render PRIVATE
  AOTRACK_BENCH_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
