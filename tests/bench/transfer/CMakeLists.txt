# bench_upload: template upload time through skytrack-link as a ratio to the ideal time (not run by ctest).
add_executable(bench_upload bench_upload.cpp)
target_link_libraries(bench_upload PRIVATE transfer_upload_harness)
add_dependencies(bench_upload skytrack-link)
skytrack_warnings(bench_upload)
