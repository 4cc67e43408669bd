# shared/ is two libraries, so that what needs a heavy dependency does not drag it everywhere:
#
#   skytrack::shared   core, every .cpp in src/: clock, errors, transports (UDP, serial, pty),
#                      endpoint strings, the event loop, the rate limiter and its sender, UDP batching.
#                      Depends on nothing but the C++ and POSIX libraries; compiles with g++ 12 and
#                      clang-14 (the libFuzzer build links it), so it uses skytrack::expected only.
#   skytrack::config   config/: YAML loading with file:line:field errors (yaml-cpp) and the spdlog
#                      console logger. Not built with SKYTRACK_FUZZ.
#
# The pass-through emulator (skytrack-link) is a tool, in tools/link.
# Public headers of both live in include/skytrack/shared/. shared/ never depends on protocol/.
file(GLOB SKYTRACK_SHARED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skytrack_shared STATIC ${SKYTRACK_SHARED_SOURCES})
add_library(skytrack::shared ALIAS skytrack_shared)
target_include_directories(skytrack_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(skytrack_shared PRIVATE SKYTRACK_VERSION="${PROJECT_VERSION}")
find_package(Threads REQUIRED)
target_link_libraries(skytrack_shared PUBLIC Threads::Threads util)  # util: openpty()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # skytrack::expected falls back to tl::expected (libexpected-dev) where <expected> is unusable.
  find_path(TL_EXPECTED_INCLUDE tl/expected.hpp REQUIRED)
  target_include_directories(skytrack_shared SYSTEM PUBLIC ${TL_EXPECTED_INCLUDE})
endif()
skytrack_warnings(skytrack_shared)

if(NOT SKYTRACK_FUZZ)
  find_package(yaml-cpp REQUIRED)
  find_package(spdlog REQUIRED)
  add_library(skytrack_config STATIC config/config.cpp config/logging.cpp)
  add_library(skytrack::config ALIAS skytrack_config)
  target_link_libraries(skytrack_config PUBLIC skytrack::shared yaml-cpp spdlog::spdlog)
  skytrack_warnings(skytrack_config)
endif()
