# skytrack::protocol — MAVLink 2 wire format, the skytrack dialect, signing, chunked transfers, tlog.
# protocol/dialect/skytrack.xml is the single source of truth for the messages: mavgen_cpp.py turns it into
# <skytrack/protocol/messages.hpp> and the run-time registry in the build folder at build time.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(OpenSSL REQUIRED)

set(SKYTRACK_DIALECT_XML ${CMAKE_CURRENT_SOURCE_DIR}/dialect/skytrack.xml)
set(SKYTRACK_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Where the node-mavlink conformance peer (tests/conformance) reads our dialect from.
set(SKYTRACK_DIALECT_JSON ${SKYTRACK_GENERATED_DIR}/skytrack_dialect.json CACHE INTERNAL "")
set(generated
    ${SKYTRACK_GENERATED_DIR}/include/skytrack/protocol/messages.hpp
    ${SKYTRACK_GENERATED_DIR}/src/dialect_table.cpp
    ${SKYTRACK_GENERATED_DIR}/skytrack_dialect.json)
file(GLOB dialect_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dialect/*.xml)
add_custom_command(
  OUTPUT ${generated}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/generator/mavgen_cpp.py ${SKYTRACK_DIALECT_XML}
          ${SKYTRACK_GENERATED_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generator/mavgen_cpp.py ${dialect_files}
  COMMENT "Generating the skytrack dialect's C++ from ${SKYTRACK_DIALECT_XML}"
  VERBATIM)
add_custom_target(skytrack_protocol_generated DEPENDS ${generated})

file(GLOB protocol_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skytrack_protocol STATIC ${protocol_sources} ${SKYTRACK_GENERATED_DIR}/src/dialect_table.cpp)
add_library(skytrack::protocol ALIAS skytrack_protocol)
add_dependencies(skytrack_protocol skytrack_protocol_generated)
target_include_directories(skytrack_protocol
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${SKYTRACK_GENERATED_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skytrack_protocol PUBLIC skytrack::shared PRIVATE OpenSSL::Crypto)
skytrack_warnings(skytrack_protocol)
if(SKYTRACK_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # Coverage for libFuzzer and the sanitizers inside the library the fuzz targets drive.
  target_compile_options(skytrack_protocol PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(skytrack_protocol INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(transfer)
add_subdirectory(video)
if(NOT SKYTRACK_FUZZ)
  add_subdirectory(tools)
endif()
