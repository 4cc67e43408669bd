# bench_uplink: template upload, selection to lock and stick-to-gimbal latency at 2400..57600 bit/s with and
# without loss, real payload and link processes (not run by ctest).  BUILD/bin/bench_uplink --help
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(bench_uplink bench_uplink.cpp)
target_include_directories(bench_uplink PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e/system
                           ${PROJECT_SOURCE_DIR}/tests/loopback/payload)
target_link_libraries(bench_uplink PRIVATE skytrack::gcs_client skytrack::protocol skytrack::transfer
                      skytrack::testsupport GTest::gtest ${OpenCV_LIBS})
add_dependencies(bench_uplink skytrack-payload skytrack-link)
skytrack_warnings(bench_uplink)
