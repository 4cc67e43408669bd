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
add_library(skytrack_gimbal STATIC ${SKYTRACK_GIMBAL_SOURCES})
add_library(skytrack::gimbal ALIAS skytrack_gimbal)
target_include_directories(skytrack_gimbal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skytrack_gimbal PUBLIC skytrack::shared)
if(SKYTRACK_WITH_SOCKETCAN)
  target_compile_definitions(skytrack_gimbal PUBLIC SKYTRACK_GIMBAL_SOCKETCAN=1)
endif()
skytrack_warnings(skytrack_gimbal)

# Simulated devices for functional tests: a FAULHABER RS232 controller and a CiA 402 drive.
add_library(skytrack_gimbal_testing STATIC testing/src/faulhaber_sim.cpp testing/src/cia402_sim.cpp)
add_library(skytrack::gimbal_testing ALIAS skytrack_gimbal_testing)
target_include_directories(skytrack_gimbal_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
target_link_libraries(skytrack_gimbal_testing PUBLIC skytrack::gimbal)
skytrack_warnings(skytrack_gimbal_testing)
