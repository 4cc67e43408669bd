# skytrack::linkemu — the emulator's pure parts (frame scanner, fault model, config) and the relay;
# skytrack-link — its program. The library links skytrack::shared and skytrack::config only (never
# protocol/); the program adds protocol/ for its return-path gate (checksums and signatures, frame_gate.cpp).
add_library(skytrack_linkemu STATIC src/frame_scanner.cpp src/fault_model.cpp src/byte_faults.cpp src/emulator_config.cpp src/relay.cpp)
add_library(skytrack::linkemu ALIAS skytrack_linkemu)
target_include_directories(skytrack_linkemu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skytrack_linkemu PUBLIC skytrack::shared skytrack::config)
skytrack_warnings(skytrack_linkemu)

find_package(CLI11 REQUIRED)
add_executable(skytrack-link src/main.cpp src/frame_gate.cpp)
target_link_libraries(skytrack-link PRIVATE skytrack::linkemu skytrack::protocol CLI11::CLI11)
skytrack_warnings(skytrack-link)
# g++ 12 at -O2 reports a "potential null pointer dereference" inside CLI11 2.1's own
# CLI::detail::split (inlined from the system header), not in our code.
set_source_files_properties(src/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
