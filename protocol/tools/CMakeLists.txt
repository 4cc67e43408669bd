# skytrack-mav: dump/encode MAVLink traffic of the dialect as JSON lines (a debugging tool for links).
# The JSON mapping is a small library so the conformance tests compare against exactly what the tool prints.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(skytrack_mav_json STATIC json_codec.cpp)
target_include_directories(skytrack_mav_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skytrack_mav_json PUBLIC skytrack::protocol nlohmann_json::nlohmann_json)
skytrack_warnings(skytrack_mav_json)

add_executable(skytrack-mav main.cpp byte_source.cpp)
target_link_libraries(skytrack-mav PRIVATE skytrack_mav_json CLI11::CLI11)
skytrack_warnings(skytrack-mav)
