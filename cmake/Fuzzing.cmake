# libFuzzer build (clang only): -DAOTRACK_FUZZ=ON instruments every library for coverage and
# ASan + UBSan, and adds the fuzz/ targets. Use its own build tree (`make fuzz` uses build-fuzz).
option(AOTRACK_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(AOTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AOTRACK_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
