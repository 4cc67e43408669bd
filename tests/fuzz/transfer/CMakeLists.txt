# libFuzzer over template and frame reassembly fed by the stream parser; built only with -DSKYTRACK_FUZZ=ON
# (clang). CI runs it for a bounded time from the committed seed corpus; a crash fails the test.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz/transfer: libFuzzer needs clang (configure with CXX=clang++-14); skipped")
  return()
endif()
skytrack_fuzz_test(NAME fuzz_transfer SOURCES fuzz_transfer.cpp LIBS skytrack::transfer MAX_LEN 8192)
