skytrack_test(NAME unit_payload
  SOURCES test_config.cpp test_frame_ring.cpp test_param_table.cpp test_message_scheduler.cpp
          test_commands.cpp test_watchdogs.cpp test_mode_logic.cpp test_loop_stats.cpp
  LIBS skytrack::payload_core skytrack::testsupport
  LABELS unit)
