# bench: Google Benchmark programs; run them from build/bin and report medians (docs/results.md).
function(aotrack_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main
                                        aotrack_warnings)
endfunction()

aotrack_add_bench(bench_sun_position SOURCES sun_position_bench.cpp LIBS aotrack_flare)
