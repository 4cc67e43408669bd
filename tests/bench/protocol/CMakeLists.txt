# Google Benchmark figures for the protocol (not run by ctest): parser throughput, encode rate, signing cost.
#   cmake --build BUILD --target bench_protocol && BUILD/bin/bench_protocol
if(NOT SKYTRACK_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(bench_protocol bench_protocol.cpp)
target_link_libraries(bench_protocol PRIVATE skytrack::protocol benchmark::benchmark benchmark::benchmark_main)
skytrack_warnings(bench_protocol)
