# skytrack::gcs_mission — mission files: parse + validate (pure), and the runner (needs the ground link).
find_package(yaml-cpp REQUIRED)
add_library(skytrack_gcs_mission STATIC src/mission_parse.cpp)
add_library(skytrack::gcs_mission ALIAS skytrack_gcs_mission)
target_include_directories(skytrack_gcs_mission PUBLIC include)
target_link_libraries(skytrack_gcs_mission PUBLIC skytrack::shared PRIVATE yaml-cpp)
skytrack_warnings(skytrack_gcs_mission)
