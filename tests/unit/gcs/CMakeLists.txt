skytrack_test(NAME unit_gcs_joystick SOURCES test_shaping.cpp test_streamer.cpp
              LIBS skytrack::gcs_joystick LABELS unit)
skytrack_test(NAME unit_gcs_mission SOURCES test_mission_parse.cpp
              LIBS skytrack::gcs_mission skytrack::testsupport LABELS unit)
skytrack_test(NAME unit_gcs_session SOURCES test_session_writer.cpp
              LIBS skytrack::gcs_session skytrack::testsupport opencv_imgcodecs LABELS unit)
