add_library(transfer_upload_harness STATIC upload_harness.cpp)
target_include_directories(transfer_upload_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(transfer_upload_harness PUBLIC skytrack::transfer skytrack::protocol skytrack::shared
                      skytrack::testsupport)
skytrack_warnings(transfer_upload_harness)

skytrack_test(NAME loopback_transfer SOURCES test_upload_over_link.cpp test_frames_over_udp.cpp
              LIBS transfer_upload_harness LABELS loopback TIMEOUT 300)
add_dependencies(loopback_transfer skytrack-link)
