# The real skytrack-payload against node-mavlink (standard_peer.js) playing an autopilot's gimbal manager and a
# ground station's camera client, with common.xml messages only. Skips with a message without node_modules.
find_package(nlohmann_json REQUIRED)
skytrack_test(NAME conformance_standard_peer SOURCES test_standard_peer.cpp
              LIBS skytrack::protocol skytrack::transfer skytrack::testsupport nlohmann_json::nlohmann_json
              LABELS conformance TIMEOUT 120 SERIAL)
target_include_directories(conformance_standard_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e/system
                           ${PROJECT_SOURCE_DIR}/tests/loopback/payload)
add_dependencies(conformance_standard_peer skytrack-payload)
