# The payload process over UDP loopback (loopback), and its frame loop closed through the simulated
# gimbal faster than real time: 60 simulated s of sim: and CarChase2 through crop: (e2e: ~1-2 min of CPU).
skytrack_test(NAME loopback_payload SOURCES test_payload_process.cpp test_ring_and_placement.cpp
              LIBS skytrack::payload_app skytrack::testsupport LABELS loopback TIMEOUT 180)
add_dependencies(loopback_payload skytrack-payload)
skytrack_test(NAME loopback_payload_camera_faults SOURCES test_camera_faults.cpp
              LIBS skytrack::payload_app skytrack::testsupport LABELS loopback)
skytrack_test(NAME loopback_payload_closed_loop SOURCES test_closed_loop.cpp
              LIBS skytrack::payload_app skytrack::testsupport LABELS e2e TIMEOUT 600)
