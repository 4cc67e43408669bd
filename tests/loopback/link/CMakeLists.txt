skytrack_test(NAME loopback_link
              SOURCES test_udp.cpp test_pty.cpp test_event_loop.cpp test_sender.cpp test_skytrack_link.cpp
              LIBS skytrack::shared skytrack::testsupport
              LABELS loopback TIMEOUT 180)
# The emulator is started as a real process.
add_dependencies(loopback_link skytrack-link)
# The protocol's paced (stamp-at-send) sender over the shared rate limiter, on real UDP sockets.
skytrack_test(NAME loopback_paced_sender SOURCES test_paced_sender.cpp
              LIBS skytrack::protocol skytrack::shared LABELS loopback TIMEOUT 60)
