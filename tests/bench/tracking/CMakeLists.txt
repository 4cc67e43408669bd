# bench_tracking: ZNCC kernel per window, 36-rotation whole-frame re-detection at 640x480 (paper's brute
# force vs the pyramid), update() per frame while tracking; `--malloc=tuned` repeats it with glibc's
# allocator told to keep matchTemplate's buffers (Google Benchmark; not run by ctest).
#   cmake --build BUILD --target bench_tracking && BUILD/bin/bench_tracking && BUILD/bin/bench_tracking --malloc=tuned
if(NOT SKYTRACK_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_tracking bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE skytrack::tracking opencv_imgproc benchmark::benchmark)
skytrack_warnings(bench_tracking)
