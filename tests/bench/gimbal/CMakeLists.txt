# bench_gimbal: control law step cost, codec cost, sim step (Google Benchmark; not run by ctest).
if(SKYTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_gimbal bench_gimbal.cpp)
  target_link_libraries(bench_gimbal PRIVATE skytrack::gimbal benchmark::benchmark)
  skytrack_warnings(bench_gimbal)
endif()
