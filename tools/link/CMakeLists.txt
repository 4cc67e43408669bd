# skytrack::linkemu — the emulator's pure parts (frame scanner, fault model, config) and the relay;
# skytrack-link — its program. The library links skytrack::shared and skytrack::config only (never
# protocol/); the program adds protocol/ for its return-path gate (checksums and signatures, frame_gate.cpp).
skytrack_library(NAME linkemu
  SOURCES src/frame_scanner.cpp src/fault_model.cpp src/byte_faults.cpp src/emulator_config.cpp src/relay.cpp
  PUBLIC skytrack::shared skytrack::config)

find_package(CLI11 REQUIRED)
add_executable(skytrack-link src/main.cpp src/frame_gate.cpp)
target_link_libraries(skytrack-link PRIVATE skytrack::linkemu skytrack::protocol CLI11::CLI11)
skytrack_warnings(skytrack-link)
# g++ 12 at -O2 reports a "potential null pointer dereference" inside CLI11 2.1's own
# CLI::detail::split (inlined from the system header), not in our code.
set_source_files_properties(src/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
