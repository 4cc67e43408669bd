skytrack_test(NAME test_protocol_dialect
  SOURCES test_crc.cpp test_dialect.cpp
  LIBS skytrack::protocol skytrack::testsupport
  LABELS unit)
skytrack_test(NAME test_protocol_framing
  SOURCES test_frame.cpp test_parser.cpp test_signing.cpp test_tlog.cpp
  LIBS skytrack::protocol skytrack::testsupport
  LABELS unit)
