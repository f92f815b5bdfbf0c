cmake_minimum_required(VERSION 3.22)
project(vdock VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VDOCK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VDOCK_BUILD_TESTS "Build the unit tests" ON)
option(VDOCK_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
# Unity build: each target's sources are compiled in batches of 8 per translation unit,
# so the heavy headers (Eigen, OpenCV, nlohmann/json, gtest, libtorch) are parsed and
# their templates instantiated once per batch instead of once per file (the cold build
# CI does). Names in anonymous namespaces must therefore be unique within a target.
option(VDOCK_UNITY_BUILD "Compile each target's sources in unity batches" ON)
if(VDOCK_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(VDOCK_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings inside std::regex under ASan.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# aruco (OpenCV contrib, Apache-2.0): ChArUco boards for vdock calibrate-stereo.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# AprilTag 3 (BSD-2, libapriltag-dev): the tag on the simulated marker and the AprilTag
# baseline of the accuracy experiment. Imported as vdock::apriltag.
find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET GLOBAL apriltag)
add_library(vdock::apriltag ALIAS PkgConfig::APRILTAG)
if(VDOCK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(VDOCK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

include(cmake/vdock.cmake)

# Layers, in dependency order: a layer depends only on the layers listed before it
# (checked on the libraries' links at configure time by vdock_check_layers).
set(VDOCK_LAYERS core geometry camera target io vision learn estimate sim vehicle control experiment)
foreach(layer ${VDOCK_LAYERS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
vdock_check_layers(${VDOCK_LAYERS})
add_subdirectory(apps/vdock)
if(VDOCK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(VDOCK_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
