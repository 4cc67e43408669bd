# Project-wide build helpers: warnings, sanitizers, and the one way to declare a test.
include_guard(GLOBAL)

set(SKYTRACK_WARNINGS -Wall -Wextra -Wshadow -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual
    -Wcast-align -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)

if(SKYTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SKYTRACK_FUZZ)
  # Coverage instrumentation for every library the fuzz targets link (not only the harness), so
  # libFuzzer sees the parser's branches; the targets themselves add -fsanitize=fuzzer to link main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# skytrack_warnings(TARGET): the strict warning set, errors in CI (SKYTRACK_WERROR).
option(SKYTRACK_WERROR "Treat warnings as errors" OFF)
function(skytrack_warnings target)
  target_compile_options(${target} PRIVATE ${SKYTRACK_WARNINGS})
  if(SKYTRACK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# skytrack_library(NAME name SOURCES ... [INCLUDE dir] [PRIVATE_SRC] [SYSTEM_INCLUDES dir...]
#                  [PUBLIC lib...] [PRIVATE lib...])
# The one way to declare a library: the static target skytrack_<name> and its alias skytrack::<name>, its
# public headers (INCLUDE, default include/ of the calling folder), src/ as a private include folder with
# PRIVATE_SRC, what it links, and the strict warnings. Anything more (definitions, extra sources) follows the
# call on skytrack_<name>.
function(skytrack_library)
  cmake_parse_arguments(L "PRIVATE_SRC" "NAME;INCLUDE" "SOURCES;SYSTEM_INCLUDES;PUBLIC;PRIVATE" ${ARGN})
  if(NOT L_NAME OR NOT L_SOURCES)
    message(FATAL_ERROR "skytrack_library: give NAME and SOURCES")
  endif()
  if(NOT L_INCLUDE)
    set(L_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  set(target skytrack_${L_NAME})
  add_library(${target} STATIC ${L_SOURCES})
  add_library(skytrack::${L_NAME} ALIAS ${target})
  if(L_PRIVATE_SRC)
    target_include_directories(${target} PUBLIC ${L_INCLUDE} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  else()
    target_include_directories(${target} PUBLIC ${L_INCLUDE})
  endif()
  if(L_SYSTEM_INCLUDES)
    target_include_directories(${target} SYSTEM PUBLIC ${L_SYSTEM_INCLUDES})
  endif()
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  skytrack_warnings(${target})
endfunction()

# The test executables' own sources (not the product code they test, which keeps the build type's flags):
# GoogleTest's macros and the system-test harness are most of the build, and at -O1 without debug info a
# test source compiles in about half the time of -O2 -g (test_restart_e2e.cpp: 11 s instead of 21 s).
# -DSKYTRACK_TEST_COMPILE_OPTIONS="-O0;-g" to step through a test in a debugger.
set(SKYTRACK_TEST_COMPILE_OPTIONS "-O1;-g0" CACHE STRING "compile options of the test executables' own sources")

# skytrack_test(NAME name SOURCES ... [LIBS ...] LABELS unit|loopback|conformance|fuzz|e2e|eval [TIMEOUT s] [SERIAL])
# One GoogleTest executable; every test in it becomes a CTest test carrying the labels, so
# `ctest -L unit` runs one tier.
function(skytrack_test)
  cmake_parse_arguments(T "SERIAL" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    message(FATAL_ERROR "skytrack_test(${T_NAME}): give LABELS")
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  skytrack_warnings(${T_NAME})
  target_compile_options(${T_NAME} PRIVATE ${SKYTRACK_TEST_COMPILE_OPTIONS})
  # Tests find ../shared, build/bin and the checkout through skytrack::testsupport's compiled-in paths
  # (overridable by environment variables of the same names). Labels are joined with an escaped ';'
  # because gtest_discover_tests flattens list-valued PROPERTIES into separate arguments.
  string(REPLACE ";" "\\;" labels "${T_LABELS}")
  set(serial FALSE)
  if(T_SERIAL)
    set(serial TRUE)  # whole-system tests: not beside other CPU-heavy tests on a 2-core machine
  endif()
  gtest_discover_tests(${T_NAME}
    PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT} RUN_SERIAL ${serial}
    DISCOVERY_TIMEOUT 60)
endfunction()

# skytrack_fuzz_test(NAME name SOURCES ... LIBS ... MAX_LEN bytes): a libFuzzer target (clang, with
# -DSKYTRACK_FUZZ=ON) run by CTest (label fuzz) for a bounded time from the committed seed corpus in
# the calling folder's corpus/; new inputs go to a scratch folder in the build tree, never into it.
set(SKYTRACK_FUZZ_SEED 20261214 CACHE STRING "libFuzzer -seed for the CI runs (printed by libFuzzer as 'Seed:')")
function(skytrack_fuzz_test)
  cmake_parse_arguments(F "" "NAME;MAX_LEN" "SOURCES;LIBS" ${ARGN})
  add_executable(${F_NAME} ${F_SOURCES})
  target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
  skytrack_warnings(${F_NAME})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${F_NAME}.work)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${F_NAME}
    COMMAND ${F_NAME} -max_total_time=45 -seed=${SKYTRACK_FUZZ_SEED} -print_final_stats=1 -max_len=${F_MAX_LEN}
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
  set_tests_properties(${F_NAME} PROPERTIES LABELS fuzz TIMEOUT 180)
endfunction()

# Executables land in build/bin so tests and the demo find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
