# skytrack::shared — what both peers use: clock, errors, config, logging, links, event loop, rate limiter.
# Every .cpp in src/ belongs to it; public headers live in include/skytrack/shared/.
file(GLOB SKYTRACK_SHARED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skytrack_shared STATIC ${SKYTRACK_SHARED_SOURCES})
add_library(skytrack::shared ALIAS skytrack_shared)
target_include_directories(skytrack_shared PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(skytrack_shared PRIVATE SKYTRACK_VERSION="${PROJECT_VERSION}")
find_package(Threads REQUIRED)
target_link_libraries(skytrack_shared PUBLIC Threads::Threads)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # skytrack::expected falls back to tl::expected (libexpected-dev) where <expected> is unusable.
  find_path(TL_EXPECTED_INCLUDE tl/expected.hpp REQUIRED)
  target_include_directories(skytrack_shared SYSTEM PUBLIC ${TL_EXPECTED_INCLUDE})
endif()
skytrack_warnings(skytrack_shared)
