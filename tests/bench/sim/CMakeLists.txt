# bench_sim: cost of one simulated 640x480 frame, whole and by stage (Google Benchmark; not run by ctest).
if(SKYTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE skytrack::sim skytrack::camera benchmark::benchmark)
  skytrack_warnings(bench_sim)
endif()
