skytrack_test(NAME unit_payload
  SOURCES test_config.cpp test_frame_ring.cpp test_param_table.cpp test_message_scheduler.cpp
          test_commands.cpp test_watchdogs.cpp test_mode_logic.cpp test_loop_stats.cpp test_camera_backoff.cpp
  LIBS skytrack::payload_core skytrack::testsupport
  LABELS unit)
skytrack_test(NAME unit_payload_gimbal_roles
  SOURCES test_gimbal_roles.cpp test_command_coverage.cpp test_video_messages.cpp test_stored_template.cpp
          test_tracker_state_wire.cpp
  LIBS skytrack::payload_app skytrack::testsupport
  LABELS unit)
# The payload station (station.hpp) with no sockets, on a FakeClock, in front of the real frame loop.
skytrack_test(NAME unit_payload_station
  SOURCES test_station.cpp
  LIBS skytrack::payload_app skytrack::testsupport
  LABELS unit)
