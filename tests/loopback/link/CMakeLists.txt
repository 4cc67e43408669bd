skytrack_test(NAME loopback_link
              SOURCES test_udp.cpp test_pty.cpp test_event_loop.cpp test_sender.cpp test_skytrack_link.cpp
              LIBS skytrack::shared skytrack::protocol skytrack::testsupport
              LABELS loopback TIMEOUT 180)
# The emulator is started as a real process.
add_dependencies(loopback_link skytrack-link)
# What needs real MAVLink frames: the protocol's paced (stamp-at-send) sender over the shared rate
# limiter, and skytrack-link's return path (signed and unsigned frames against garbage).
skytrack_test(NAME loopback_link_mavlink SOURCES test_paced_sender.cpp test_link_return_path.cpp
              LIBS skytrack::protocol skytrack::shared skytrack::testsupport LABELS loopback TIMEOUT 60)
add_dependencies(loopback_link_mavlink skytrack-link)
