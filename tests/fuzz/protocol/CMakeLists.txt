# libFuzzer over the stream parser and signature verifier; built only with -DSKYTRACK_FUZZ=ON and clang.
# CI runs it for a bounded time from the committed seed corpus (real frames); a crash fails the test.
# New inputs go to a scratch folder in the build tree, never into the committed corpus.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz/protocol: libFuzzer needs clang (configure with CXX=clang++-14); skipped")
  return()
endif()
set(SKYTRACK_FUZZ_SEED 20261214 CACHE STRING "libFuzzer -seed for the CI runs (printed by libFuzzer as 'Seed:')")
add_executable(fuzz_protocol_parser fuzz_stream_parser.cpp)
target_compile_options(fuzz_protocol_parser PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_protocol_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_protocol_parser PRIVATE skytrack::protocol)
skytrack_warnings(fuzz_protocol_parser)

set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_protocol_parser.work)
file(MAKE_DIRECTORY ${work})
add_test(NAME fuzz_protocol_parser
  COMMAND fuzz_protocol_parser -max_total_time=45 -seed=${SKYTRACK_FUZZ_SEED} -print_final_stats=1
          -max_len=4096 ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_protocol_parser PROPERTIES LABELS fuzz TIMEOUT 180)
