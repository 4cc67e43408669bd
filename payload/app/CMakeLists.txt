# payload/app: skytrack-payload, the on-board peer, and the pure logic it is wired from.
#   skytrack::payload_core — config, frame ring, parameter table and tunables, message scheduler, command
#                            table, watchdogs, mode logic, camera backoff, loop counters (unit-tested
#                            without any I/O)
#   skytrack-payload       — the program (built when the libraries it wires exist)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

skytrack_library(NAME payload_core PRIVATE_SRC
  SOURCES src/config.cpp src/frame_ring.cpp src/param_table.cpp src/message_scheduler.cpp src/commands.cpp
          src/watchdogs.cpp src/mode_logic.cpp src/loop_stats.cpp src/tunables.cpp src/camera_backoff.cpp
  PUBLIC skytrack::shared skytrack::protocol skytrack::config skytrack::gimbal skytrack::tracking skytrack::video
         skytrack::camera opencv_core opencv_imgproc)

# The wiring: built once the libraries it wires exist (they are written in parallel).
set(_payload_deps skytrack::protocol skytrack::transfer skytrack::config skytrack::tracking skytrack::gimbal
    skytrack::camera skytrack::sim)
set(_payload_have_all TRUE)
foreach(dep IN LISTS _payload_deps)
  if(NOT TARGET ${dep})
    set(_payload_have_all FALSE)
    message(STATUS "skytrack-payload: ${dep} not there yet, building the core only")
  endif()
endforeach()
if(_payload_have_all)
  find_package(CLI11 REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  skytrack_library(NAME payload_app
    SOURCES src/frame_loop.cpp src/frame_loop_output.cpp src/frame_loop_templates.cpp src/telemetry.cpp
            src/ground_link.cpp src/station.cpp src/station_commands.cpp src/station_params.cpp
            src/station_templates.cpp src/station_selections.cpp src/station_telemetry.cpp src/station_gimbal.cpp
            src/gimbal_roles.cpp src/video_messages.cpp src/stored_template.cpp
    PUBLIC skytrack::payload_core ${_payload_deps} opencv_imgcodecs)

  add_executable(skytrack-payload src/main.cpp src/exit_report.cpp src/options.cpp)
  target_link_libraries(skytrack-payload PRIVATE skytrack::payload_app CLI11::CLI11)
  skytrack_warnings(skytrack-payload)
  # g++ 12 at -O2 reports a "potential null pointer dereference" inside CLI11 2.1's own string code.
  set_source_files_properties(src/options.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
