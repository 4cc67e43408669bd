# Every program started with bad paths (a directory as a key or config, an unreadable file, a signing
# state that cannot be written): a message naming the path and a non-zero exit, never an abort.
skytrack_test(NAME loopback_startup SOURCES test_startup_errors.cpp
              LIBS skytrack::testsupport LABELS loopback TIMEOUT 120)
add_dependencies(loopback_startup skytrack-payload skytrack-gcs skytrack-mav skytrack-link skytrack-sim-snapshot)
