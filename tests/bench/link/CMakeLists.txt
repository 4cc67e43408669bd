# bench_link: emulator and rate limiter cost (Google Benchmark; not run by ctest).
if(SKYTRACK_BUILD_BENCHMARKS OR NOT DEFINED SKYTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_link bench_link.cpp)
  target_link_libraries(bench_link PRIVATE skytrack::linkemu skytrack::shared benchmark::benchmark)
  skytrack_warnings(bench_link)
endif()
