skytrack_test(NAME loopback_gimbal SOURCES test_faulhaber_serial.cpp test_canopen_drive.cpp
  LIBS skytrack::gimbal skytrack::gimbal_testing LABELS loopback)

# Real SocketCAN (vcan) in a QEMU guest: the program runs in the guest, the test drives the script.
if(SKYTRACK_WITH_SOCKETCAN)
  add_executable(gimbal_vcan_check vcan_check.cpp)
  target_link_libraries(gimbal_vcan_check PRIVATE skytrack::gimbal skytrack::gimbal_testing)
  skytrack_warnings(gimbal_vcan_check)
  # Declared with add_test rather than skytrack_test(): gtest_discover_tests flattens a list-valued
  # LABELS (and ENVIRONMENT) in PROPERTIES, so "loopback;qemu" would lose its second label and TIMEOUT.
  add_executable(loopback_gimbal_qemu test_vcan_qemu.cpp)
  target_link_libraries(loopback_gimbal_qemu PRIVATE skytrack::testsupport GTest::gtest GTest::gtest_main)
  skytrack_warnings(loopback_gimbal_qemu)
  target_compile_definitions(loopback_gimbal_qemu PRIVATE
    SKYTRACK_GIMBAL_QEMU_CACHE="${PROJECT_BINARY_DIR}/qemu-cache")
  add_test(NAME CanopenOnVcanInQemu.DriverAndSimulatedDrivesOverRealSocketCan COMMAND loopback_gimbal_qemu)
  set_tests_properties(CanopenOnVcanInQemu.DriverAndSimulatedDrivesOverRealSocketCan PROPERTIES
    LABELS "loopback;qemu" TIMEOUT 150 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    ENVIRONMENT "SKYTRACK_SHARED_DIR=${SKYTRACK_SHARED_DIR};SKYTRACK_BIN_DIR=${PROJECT_BINARY_DIR}/bin;SKYTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_dependencies(loopback_gimbal_qemu gimbal_vcan_check)
endif()
