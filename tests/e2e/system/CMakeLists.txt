# End-to-end: real processes (skytrack-payload, skytrack-link, skytrack-gcs) on 127.0.0.1 with free ports.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
skytrack_test(NAME e2e_system
  SOURCES test_tracking_e2e.cpp test_attacks_e2e.cpp test_bad_input_e2e.cpp test_demo_e2e.cpp
          test_gcs_killed_e2e.cpp test_ground_station_process_e2e.cpp
  LIBS skytrack::protocol skytrack::transfer skytrack::testsupport ${OpenCV_LIBS}
  LABELS e2e TIMEOUT 400 SERIAL)
target_include_directories(e2e_system PRIVATE ${PROJECT_SOURCE_DIR}/tests/loopback/payload)
add_dependencies(e2e_system skytrack-payload skytrack-link skytrack-gcs skytrack-sim-snapshot)

# The operator's ground station in the test process (the real gcs library; SDL's virtual joystick exists
# only in the process that attaches it) against the real payload and link processes.
find_package(SDL2 REQUIRED)
skytrack_test(NAME e2e_operator
  SOURCES test_manual_control_e2e.cpp test_restart_e2e.cpp test_real_footage_e2e.cpp test_selection_e2e.cpp
          test_slow_uplink_e2e.cpp
          test_live_video_e2e.cpp
  LIBS skytrack::gcs_client skytrack::gcs_joystick skytrack::protocol skytrack::transfer skytrack::testsupport
       SDL2::SDL2 ${OpenCV_LIBS}
  LABELS e2e TIMEOUT 400 SERIAL)
# mav_peer.hpp (system.hpp) and the payload's replay-state save period (a constant in a header).
target_include_directories(e2e_operator PRIVATE ${PROJECT_SOURCE_DIR}/tests/loopback/payload
                           ${PROJECT_SOURCE_DIR}/payload/app/include)
add_dependencies(e2e_operator skytrack-payload skytrack-link)
