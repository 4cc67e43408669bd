# skytrack-gcs and its libraries: console/, joystick/, mission/, session/, app/ (each its own CMakeLists).
foreach(part session mission joystick client console app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
