# bench_gcs: console redraw cost, setpoint streamer rate/jitter on a real clock, key-to-selection time
# (Google Benchmark; not run by ctest).  cmake --build BUILD --target bench_gcs && BUILD/bin/bench_gcs
if(NOT SKYTRACK_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(bench_gcs bench_gcs.cpp)
target_link_libraries(bench_gcs PRIVATE skytrack::gcs_console skytrack::gcs_client skytrack::gcs_joystick
                      opencv_imgcodecs opencv_imgproc benchmark::benchmark)
skytrack_warnings(bench_gcs)
