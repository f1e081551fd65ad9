cmake_minimum_required(VERSION 3.25)
project(stripeslam VERSION 0.1.0 LANGUAGES C CXX)

# Batch SLAM smoother for camera + line-laser robots. One library per
# top-level folder; the layer order is
#   frontend -> backend -> calibration -> simulation -> apps
# and each library links only to the layers before it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRIPESLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STRIPESLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STRIPESLAM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(STRIPESLAM_WERROR "Treat warnings as errors" OFF)
# libFuzzer targets of the input parsers (clang; preset `fuzz`).
option(STRIPESLAM_FUZZ "Build the libFuzzer targets in tests/fuzz" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Helpers)

add_compile_options(-Wall -Wextra)
if(STRIPESLAM_WERROR)
  add_compile_options(-Werror)
endif()
if(STRIPESLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include_directories(${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(frontend)
add_subdirectory(backend)
add_subdirectory(calibration)
add_subdirectory(simulation)
# calibration/ and simulation/ join as their libraries land.
add_subdirectory(apps)

if(STRIPESLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRIPESLAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
