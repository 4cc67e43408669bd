# libFuzzer over the stream parser and signature verifier; built only with -DSKYTRACK_FUZZ=ON and clang.
# CI runs it for a bounded time from the committed seed corpus (real frames); a crash fails the test.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz/protocol: libFuzzer needs clang (configure with CXX=clang++-14); skipped")
  return()
endif()
skytrack_fuzz_test(NAME fuzz_protocol_parser SOURCES fuzz_stream_parser.cpp LIBS skytrack::protocol MAX_LEN 4096)
