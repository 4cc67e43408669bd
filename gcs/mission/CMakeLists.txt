# skytrack::gcs_mission — mission files: parse + validate (pure, no protocol), and
# skytrack::gcs_runner, which runs them against a live Station.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_library(skytrack_gcs_mission STATIC src/mission_parse.cpp src/mission_validate.cpp)
add_library(skytrack::gcs_mission ALIAS skytrack_gcs_mission)
target_include_directories(skytrack_gcs_mission PUBLIC include)
target_link_libraries(skytrack_gcs_mission PUBLIC skytrack::shared skytrack::config)
skytrack_warnings(skytrack_gcs_mission)

add_library(skytrack_gcs_runner STATIC src/runner.cpp)
add_library(skytrack::gcs_runner ALIAS skytrack_gcs_runner)
target_link_libraries(skytrack_gcs_runner PUBLIC skytrack::gcs_mission skytrack::gcs_client PRIVATE opencv_imgcodecs)
skytrack_warnings(skytrack_gcs_runner)
