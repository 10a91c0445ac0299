cmake_minimum_required(VERSION 3.25)
project(aotrack VERSION 0.1.0 LANGUAGES CXX)

# aotrack: detect and track aircraft in airborne camera images, keeping lens flares out.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(AOTRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AOTRACK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AOTRACK_WERROR "Treat warnings as errors" OFF)
include(cmake/Sanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings for our own targets only.
add_library(aotrack_warnings INTERFACE)
target_compile_options(aotrack_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                  -Wnon-virtual-dtor -Wconversion-null)
if(AOTRACK_WERROR)
  target_compile_options(aotrack_warnings INTERFACE -Werror)
endif()

# Modules, lowest first: dependencies point down (app -> modules -> core).
add_subdirectory(core)
add_subdirectory(flare)
add_subdirectory(app)

if(AOTRACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(AOTRACK_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
