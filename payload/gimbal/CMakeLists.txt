# skytrack::gimbal — control law, driver interface, backends (sim, faulhaber-serial, canopen).
# Depends only on skytrack::shared. The SocketCAN transport is built when SKYTRACK_WITH_SOCKETCAN
# is on and <linux/can.h> exists; the in-process CAN bus and the CANopen backend always are.
include(CheckIncludeFileCXX)
set(SKYTRACK_GIMBAL_SOURCES
  src/can_bus.cpp src/canopen_driver.cpp src/canopen_protocol.cpp src/config.cpp
  src/control_law.cpp src/driver.cpp src/factory.cpp src/faulhaber_driver.cpp src/faulhaber_protocol.cpp
  src/params.cpp src/sim_gimbal.cpp src/target_tracker.cpp)
check_include_file_cxx(linux/can.h SKYTRACK_HAVE_LINUX_CAN_H)
if(NOT SKYTRACK_HAVE_LINUX_CAN_H)
  message(FATAL_ERROR "payload/gimbal needs <linux/can.h> (struct can_frame) for its CAN bus interface")
endif()
if(SKYTRACK_WITH_SOCKETCAN)
  list(APPEND SKYTRACK_GIMBAL_SOURCES src/socketcan_bus.cpp)
endif()
skytrack_library(NAME gimbal PRIVATE_SRC SOURCES ${SKYTRACK_GIMBAL_SOURCES} PUBLIC skytrack::shared)
if(SKYTRACK_WITH_SOCKETCAN)
  target_compile_definitions(skytrack_gimbal PUBLIC SKYTRACK_GIMBAL_SOCKETCAN=1)
endif()

# Simulated devices for functional tests: a FAULHABER RS232 controller and a CiA 402 drive.
skytrack_library(NAME gimbal_testing SOURCES testing/src/faulhaber_sim.cpp testing/src/cia402_sim.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include PUBLIC skytrack::gimbal)
