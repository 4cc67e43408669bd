# Against an independent MAVLink implementation: npm node-mavlink 2.3.0 (tests/conformance/package.json,
# installed by tools/setup-debian.sh). Skips with a message when node or node_modules are missing.
skytrack_test(NAME test_protocol_conformance
  SOURCES test_node_mavlink.cpp
  LIBS skytrack::protocol skytrack_mav_json skytrack::testsupport
  LABELS conformance
  TIMEOUT 300)
target_compile_definitions(test_protocol_conformance PRIVATE SKYTRACK_DIALECT_JSON="${SKYTRACK_DIALECT_JSON}")
