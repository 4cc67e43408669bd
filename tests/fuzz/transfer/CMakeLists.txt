# libFuzzer over template and frame reassembly fed by the stream parser; built only with -DSKYTRACK_FUZZ=ON
# (clang). CI runs it for a bounded time from the committed seed corpus; a crash fails the test.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz/transfer: libFuzzer needs clang (configure with CXX=clang++-14); skipped")
  return()
endif()
add_executable(fuzz_transfer fuzz_transfer.cpp)
target_compile_options(fuzz_transfer PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_transfer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_transfer PRIVATE skytrack::transfer)
skytrack_warnings(fuzz_transfer)

set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_transfer.work)
file(MAKE_DIRECTORY ${work})
add_test(NAME fuzz_transfer
  COMMAND fuzz_transfer -max_total_time=45 -seed=${SKYTRACK_FUZZ_SEED} -print_final_stats=1 -max_len=8192
          ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_transfer PROPERTIES LABELS fuzz TIMEOUT 180)
