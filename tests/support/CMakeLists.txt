# skytrack::testsupport — what tests share: where things are, free ports, loopback sockets, child processes.
skytrack_library(NAME testsupport SOURCES src/paths.cpp src/process.cpp src/ports.cpp src/udp.cpp
  PUBLIC skytrack::shared GTest::gtest)
target_compile_definitions(skytrack_testsupport PRIVATE
  SKYTRACK_DEFAULT_SHARED_DIR="${SKYTRACK_SHARED_DIR}"
  SKYTRACK_DEFAULT_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  SKYTRACK_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
