skytrack_test(NAME unit_gcs_joystick SOURCES test_shaping.cpp test_streamer.cpp
              LIBS skytrack::gcs_joystick LABELS unit)
