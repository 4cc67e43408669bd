# skytrack-gcs and its libraries: console/, joystick/, mission/, session/, app/ (each its own CMakeLists).
foreach(part session mission joystick client console app)
  add_subdirectory(${part})
endforeach()
