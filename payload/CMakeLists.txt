# skytrack-payload and its libraries: camera/, tracking/, gimbal/, sim/, app/ (each its own CMakeLists).
foreach(part tracking camera gimbal sim app eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
