skytrack_test(NAME unit_gimbal
  SOURCES test_control_law.cpp test_sim_gimbal.cpp test_faulhaber_protocol.cpp test_canopen_protocol.cpp
          test_config.cpp test_params.cpp test_closed_loop.cpp
  LIBS skytrack::gimbal LABELS unit)
