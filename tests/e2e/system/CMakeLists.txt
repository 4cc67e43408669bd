# End-to-end: real processes (skytrack-payload, skytrack-link, skytrack-gcs) on 127.0.0.1 with free ports.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
skytrack_test(NAME e2e_system
  SOURCES test_tracking_e2e.cpp test_attacks_e2e.cpp test_bad_input_e2e.cpp test_demo_e2e.cpp
  LIBS skytrack::protocol skytrack::transfer skytrack::testsupport ${OpenCV_LIBS}
  LABELS e2e TIMEOUT 400 SERIAL)
target_include_directories(e2e_system PRIVATE ${PROJECT_SOURCE_DIR}/tests/loopback/payload)
foreach(t skytrack-payload skytrack-link skytrack-gcs skytrack-sim-snapshot)
  if(TARGET ${t})
    add_dependencies(e2e_system ${t})
  endif()
endforeach()
