skytrack_test(NAME test_protocol_dialect
  SOURCES test_crc.cpp test_dialect.cpp
  LIBS skytrack::protocol skytrack::testsupport
  LABELS unit)
skytrack_test(NAME test_protocol_framing
  SOURCES test_frame.cpp test_parser.cpp test_peer_parser.cpp test_signing.cpp test_tlog.cpp
  LIBS skytrack::protocol skytrack::testsupport
  LABELS unit)
skytrack_test(NAME test_skytrack_mav
  SOURCES test_skytrack_mav.cpp
  LIBS skytrack::protocol skytrack::testsupport util
  LABELS unit)
add_dependencies(test_skytrack_mav skytrack-mav)
