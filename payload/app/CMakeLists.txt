# payload/app: skytrack-payload, the on-board peer, and the pure logic it is wired from.
#   skytrack::payload_core — config, frame ring, parameter table, message scheduler, command table,
#                            watchdogs, mode logic, loop counters (unit-tested without any I/O)
#   skytrack-payload       — the program (built when the libraries it wires exist)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(yaml-cpp REQUIRED)

add_library(skytrack_payload_core STATIC
  src/config.cpp src/frame_ring.cpp src/param_table.cpp src/message_scheduler.cpp src/commands.cpp
  src/watchdogs.cpp src/mode_logic.cpp src/loop_stats.cpp)
add_library(skytrack::payload_core ALIAS skytrack_payload_core)
target_include_directories(skytrack_payload_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skytrack_payload_core PUBLIC skytrack::shared opencv_core opencv_imgproc
                      PRIVATE yaml-cpp)
skytrack_warnings(skytrack_payload_core)
