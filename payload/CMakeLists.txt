# skytrack-payload and its libraries: camera/, tracking/, gimbal/, sim/, app/ (each its own CMakeLists).
foreach(part tracking camera gimbal sim video app)
  add_subdirectory(${part})
endforeach()
