skytrack_test(NAME unit_gcs_joystick SOURCES test_shaping.cpp test_streamer.cpp
              LIBS skytrack::gcs_joystick LABELS unit)
skytrack_test(NAME unit_gcs_mission SOURCES test_mission_parse.cpp
              LIBS skytrack::gcs_mission skytrack::testsupport LABELS unit)
skytrack_test(NAME unit_gcs_session SOURCES test_session_writer.cpp
              LIBS skytrack::gcs_session skytrack::testsupport opencv_imgcodecs LABELS unit)
skytrack_test(NAME unit_gcs_console SOURCES test_console_keys.cpp test_terminal_graphics.cpp test_frame_renderer.cpp
              LIBS skytrack::gcs_console opencv_imgproc util LABELS unit)
skytrack_test(NAME unit_gcs_client SOURCES test_ground_station.cpp test_ground_station_selection.cpp test_gcs_config.cpp test_receive_check.cpp
              test_uplink_budget.cpp test_image_limits.cpp test_live_video_plan.cpp
              LIBS skytrack::gcs_client skytrack::gcs_runner skytrack::testsupport opencv_imgcodecs LABELS unit)
