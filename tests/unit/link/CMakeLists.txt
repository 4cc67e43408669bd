skytrack_test(NAME unit_link
              SOURCES test_endpoint.cpp test_rate_limiter.cpp test_batcher.cpp test_event_loop_fake.cpp
                      test_frame_scanner.cpp test_fault_model.cpp test_byte_faults.cpp test_config.cpp
              LIBS skytrack::linkemu skytrack::config skytrack::shared skytrack::testsupport
              LABELS unit)
