find_package(SDL2 REQUIRED)
skytrack_test(NAME loopback_gcs_joystick SOURCES test_virtual_joystick.cpp
              LIBS skytrack::gcs_joystick SDL2::SDL2 LABELS loopback)
