skytrack_test(NAME loopback_gimbal SOURCES test_faulhaber_serial.cpp test_canopen_drive.cpp
  LIBS skytrack::gimbal skytrack::gimbal_testing LABELS loopback)

# Real SocketCAN (vcan) in a QEMU guest: the program runs in the guest, the test drives the script.
if(SKYTRACK_WITH_SOCKETCAN)
  add_executable(gimbal_vcan_check vcan_check.cpp)
  target_link_libraries(gimbal_vcan_check PRIVATE skytrack::gimbal skytrack::gimbal_testing)
  skytrack_warnings(gimbal_vcan_check)
  skytrack_test(NAME loopback_gimbal_qemu SOURCES test_vcan_qemu.cpp LIBS skytrack::testsupport
                LABELS loopback qemu TIMEOUT 150)
  target_compile_definitions(loopback_gimbal_qemu PRIVATE
    SKYTRACK_GIMBAL_QEMU_CACHE="${PROJECT_BINARY_DIR}/qemu-cache")
  add_dependencies(loopback_gimbal_qemu gimbal_vcan_check)
endif()
