find_package(SDL2 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
skytrack_test(NAME loopback_gcs_joystick SOURCES test_virtual_joystick.cpp
              LIBS skytrack::gcs_joystick skytrack::testsupport SDL2::SDL2 LABELS loopback)

# The scripted payload peer the ground station's system tests talk to (build/bin/gcs_payload_peer).
add_executable(gcs_payload_peer payload_peer.cpp)
target_link_libraries(gcs_payload_peer PRIVATE skytrack::protocol skytrack::transfer skytrack::shared
                      opencv_imgcodecs opencv_imgproc)
skytrack_warnings(gcs_payload_peer)

skytrack_test(NAME loopback_gcs_mission SOURCES test_mission_run.cpp
              LIBS skytrack::testsupport skytrack::protocol LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_mission gcs_payload_peer skytrack-gcs skytrack-payload)
skytrack_test(NAME loopback_gcs_console SOURCES test_console_tmux.cpp
              LIBS skytrack::testsupport LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_console skytrack-payload skytrack-gcs)
skytrack_test(NAME loopback_gcs_view SOURCES test_console_view.cpp
              LIBS skytrack::testsupport skytrack::video LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_view gcs_payload_peer skytrack-gcs)
skytrack_test(NAME loopback_gcs_signing SOURCES test_downlink_signing.cpp
              LIBS skytrack::testsupport skytrack::protocol skytrack::shared LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_signing gcs_payload_peer skytrack-gcs)
skytrack_test(NAME loopback_gcs_sixel SOURCES test_console_sixel.cpp
              LIBS skytrack::testsupport util LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_sixel skytrack-payload skytrack-gcs)
skytrack_test(NAME loopback_gcs_xterm SOURCES test_console_xterm.cpp
              LIBS skytrack::testsupport opencv_imgcodecs LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_xterm gcs_payload_peer skytrack-gcs)
skytrack_test(NAME loopback_gcs_live_console SOURCES test_console_live_video.cpp
              LIBS skytrack::testsupport skytrack::video LABELS loopback TIMEOUT 200)
add_dependencies(loopback_gcs_live_console gcs_payload_peer skytrack-gcs)
