cmake_minimum_required(VERSION 3.25)
project(skytrack VERSION 0.1.0 DESCRIPTION "On-board visual tracker for a UAV gimbal camera, and its ground station"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SKYTRACK_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKYTRACK_WITH_SOCKETCAN "Build the CANopen gimbal backend on Linux SocketCAN" ON)
option(SKYTRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SKYTRACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SKYTRACK_FUZZ "Build only protocol/ and shared/ plus the libFuzzer targets (needs clang)" OFF)
set(SKYTRACK_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The team's shared folder (reference, data); tests that need ../shared/data skip when it is absent")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(Skytrack)

add_subdirectory(shared)
add_subdirectory(protocol)
if(NOT SKYTRACK_FUZZ)
  add_subdirectory(payload)
  add_subdirectory(gcs)
  add_subdirectory(tools)
endif()
if(SKYTRACK_BUILD_TESTS OR SKYTRACK_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
