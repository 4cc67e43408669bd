skytrack_test(NAME test_protocol_dialect
  SOURCES test_crc.cpp test_dialect.cpp
  LIBS skytrack::protocol skytrack::testsupport
  LABELS unit)
